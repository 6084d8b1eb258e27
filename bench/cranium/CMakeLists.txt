# cranium_bench: prints CRANIUM's throughput, latency and recompute figures (not a test).
add_executable(cranium_bench
  cranium_bench.cpp
  baseline_queue.cpp
  ring_workload.cpp
)
target_link_libraries(cranium_bench PRIVATE cranium)

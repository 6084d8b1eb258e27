# episode_bench: wall seconds of the default episode with and without video, and the video's
# per-frame cost; soak_bench: resident memory through a one-hour simulated episode.
foreach(bench episode_bench soak_bench)
  add_executable(${bench} ${bench}.cpp)
  target_link_libraries(${bench} PRIVATE experiments render robots)
  target_compile_definitions(${bench} PRIVATE CERA_SOURCE_DIR="${CERA_SOURCE_DIR}")
endforeach()

# scale_bench: episode cost against the building's size (generated buildings, each episode a
# `cera run` process: wall time and peak RSS).
find_package(nlohmann_json 3 REQUIRED)
add_executable(scale_bench scale_bench.cpp)
target_link_libraries(scale_bench PRIVATE robots nlohmann_json::nlohmann_json)
target_compile_definitions(scale_bench PRIVATE CERA_BINARY="$<TARGET_FILE:cera_cli>")
add_dependencies(scale_bench cera_cli)

# The benchmark itself must keep working (it once printed "met" for episodes that cera refused
# to start): one short episode in the smallest building, which must complete.
add_test(NAME bench.scale_bench_runs_an_episode
         COMMAND scale_bench --runs 1 --video-runs 0 --duration 2 --only 100 --models frontier)
set_tests_properties(bench.scale_bench_runs_an_episode PROPERTIES
                     FAIL_REGULAR_EXPRESSION "FAILED|no metrics" PASS_REGULAR_EXPRESSION "frontier .* completed")

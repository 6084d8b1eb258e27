# episode_bench: wall seconds of the default episode with and without video, and the video's
# per-frame cost; soak_bench: resident memory through a one-hour simulated episode.
foreach(bench episode_bench soak_bench)
  add_executable(${bench} ${bench}.cpp)
  target_link_libraries(${bench} PRIVATE experiments render robots)
  target_compile_definitions(${bench} PRIVATE CERA_SOURCE_DIR="${CERA_SOURCE_DIR}")
endforeach()

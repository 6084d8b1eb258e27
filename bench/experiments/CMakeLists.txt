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

# robots_bench: physics plus sensor services in the office world, beside mujoco-testspeed.
add_executable(robots_bench robots_bench.cpp)
target_link_libraries(robots_bench PRIVATE robots)
target_compile_definitions(robots_bench PRIVATE CERA_SOURCE_DIR="${CERA_SOURCE_DIR}")

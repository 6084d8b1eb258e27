# experiments: scenario files, the episode runner, metrics and outputs (library `experiments`),
# and the `cera` command (target cera_cli: the name `cera` is the CERA library's).
find_package(tinyxml2 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

add_library(experiments
  src/agent_views.cpp
  src/cli.cpp
  src/contact_episodes.cpp
  src/coverage.cpp
  src/episode_runner.cpp
  src/episode_setup.cpp
  src/episode_trace.cpp
  src/episode_video.cpp
  src/metrics_json.cpp
  src/output_files.cpp
  src/reflex_latency.cpp
  src/scenario.cpp
  src/scenario_parameters.cpp
  src/scenario_reader.cpp
  src/scenario_values.cpp
  src/scenario_writer.cpp
)
target_include_directories(experiments
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(experiments
  PUBLIC cera robots cranium
  PRIVATE render tinyxml2::tinyxml2 nlohmann_json::nlohmann_json)
# the built-in scenarios (scenarios/default.xml is what `cera run` runs without a file)
target_compile_definitions(experiments PRIVATE CERA_SCENARIOS_DIR="${CERA_SOURCE_DIR}/scenarios")

add_executable(cera_cli src/main.cpp)
target_link_libraries(cera_cli PRIVATE experiments)
set_target_properties(cera_cli PROPERTIES OUTPUT_NAME cera)

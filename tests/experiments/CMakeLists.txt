# Tests of src/experiments, one file per source topic; all labelled "experiments". The ones that
# run whole episodes also carry "episode" (ctest -L episode) and "threaded"; "episode" comes
# first because, through gtest_discover_tests, only a test's first label survives for now.
find_package(nlohmann_json 3 REQUIRED)

cera_add_gtest(NAME experiments_test
  SOURCES
    cli_test.cpp
    contact_episodes_test.cpp
    coverage_test.cpp
    episode_setup_test.cpp
    metrics_json_test.cpp
    output_files_test.cpp
    reflex_latency_test.cpp
    scenario_reader_test.cpp
    scenario_test.cpp
    scenario_writer_test.cpp
  LIBS experiments nlohmann_json::nlohmann_json
  LABELS experiments)

cera_add_gtest(NAME experiments_episode_test
  SOURCES episode_runner_test.cpp
  LIBS experiments nlohmann_json::nlohmann_json
  LABELS episode experiments threaded)

cera_add_gtest(NAME experiments_program_test
  SOURCES main_test.cpp
  LIBS experiments nlohmann_json::nlohmann_json
  LABELS episode experiments)
target_compile_definitions(experiments_program_test PRIVATE CERA_BINARY="$<TARGET_FILE:cera_cli>")
add_dependencies(experiments_program_test cera_cli)

# sweeps and model comparison (cera sweep, cera compare)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/sweep/CMakeLists.txt)
  add_subdirectory(sweep)
endif()

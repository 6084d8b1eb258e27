# Tests of src/experiments, one file per source topic; all labelled "experiments". The ones that
# run whole episodes also carry "episode" (ctest -L episode) and "threaded"; "episode" comes
# first because, through gtest_discover_tests, only a test's first label survives for now.
find_package(nlohmann_json 3 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)  # read_trace() decompresses traces

cera_add_gtest(NAME experiments_test
  SOURCES
    cli_test.cpp
    contact_episodes_test.cpp
    coverage_test.cpp
    map_quality_test.cpp
    mapping_honesty_test.cpp
    episode_setup_test.cpp
    metrics_json_test.cpp
    output_files_test.cpp
    reflex_latency_test.cpp
    report_numbers_test.cpp
    scenario_lists_test.cpp
    scenario_reader_test.cpp
    scenario_test.cpp
    scenario_writer_test.cpp
    world_command_test.cpp
  LIBS experiments PkgConfig::ZSTD nlohmann_json::nlohmann_json
  LABELS experiments)
target_include_directories(experiments_test PRIVATE ${CERA_SOURCE_DIR}/src/experiments/src)  # report_data.hpp

cera_add_gtest(NAME experiments_episode_test
  SOURCES
    episode_events_test.cpp
    episode_expectations_test.cpp
    episode_runner_test.cpp
    episode_trace_test.cpp
    episode_watchdog_test.cpp
    regression_scenarios_test.cpp
    report_command_test.cpp
    trace_commands_test.cpp
  LIBS experiments PkgConfig::ZSTD nlohmann_json::nlohmann_json
  LABELS episode experiments threaded)
# CycleWatchdog's hand-over with the CERA thread is tested on the class itself: no episode can
# place a cycle's end between the watchdog's decision and its handler on purpose.
target_include_directories(experiments_episode_test PRIVATE ${CERA_SOURCE_DIR}/src/experiments/src)

cera_add_gtest(NAME experiments_program_test
  SOURCES
    episode_folder_test.cpp
    main_test.cpp
    output_errors_test.cpp
  LIBS experiments PkgConfig::ZSTD nlohmann_json::nlohmann_json
  LABELS episode experiments)
target_compile_definitions(experiments_program_test PRIVATE CERA_BINARY="$<TARGET_FILE:cera_cli>")
add_dependencies(experiments_program_test cera_cli)

# The regression suite (ctest -L regression): every scenario of scenarios/regression/ run by the
# cera program as a user would; a test fails on any exit but 0 (4: failed expectations).
file(GLOB regression_scenarios CONFIGURE_DEPENDS ${CERA_SOURCE_DIR}/scenarios/regression/*.xml)
foreach(scenario ${regression_scenarios})
  get_filename_component(name ${scenario} NAME_WE)
  add_test(NAME regression.${name}
    COMMAND cera_cli run ${scenario} --out ${CMAKE_CURRENT_BINARY_DIR}/regression/${name} --no-video)
  set_tests_properties(regression.${name} PROPERTIES LABELS "regression" TIMEOUT 300)
endforeach()

# sweeps and model comparison (cera sweep, cera compare)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/sweep/CMakeLists.txt)
  add_subdirectory(sweep)
endif()

# Tests of cera sweep and cera compare (label "sweep"): the sweep file, the grid, statistics,
# summaries and plots without episodes (fast), and the program with short episodes (episode).
find_package(nlohmann_json 3 REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core)  # the plot tests read the PNGs back (tests/support)

cera_add_gtest(NAME experiments_sweep_test
  SOURCES
    cli_sweep_test.cpp
    compare_test.cpp
    line_plot_test.cpp
    statistics_test.cpp
    sweep_file_test.cpp
    sweep_grid_test.cpp
    sweep_merge_test.cpp
  LIBS experiments render nlohmann_json::nlohmann_json opencv_core cera_test_support
  LABELS sweep experiments)

cera_add_gtest(NAME experiments_sweep_program_test
  SOURCES sweep_command_test.cpp
  LIBS experiments nlohmann_json::nlohmann_json
  LABELS sweep episode experiments
  TIMEOUT 600)  # the acceptance runs 18-episode sweeps three times; slow on a loaded machine
target_compile_definitions(experiments_sweep_program_test PRIVATE CERA_BINARY="$<TARGET_FILE:cera_cli>")
add_dependencies(experiments_sweep_program_test cera_cli)

# CRANIUM tests. Those that start threads are in their own executable, labelled "threaded",
# so that the ThreadSanitizer run can select them: ctest -L threaded.
find_package(nlohmann_json REQUIRED)

cera_add_gtest(NAME cranium_tests
  SOURCES
    clock_test.cpp
    context_index_test.cpp
    item_store_model_test.cpp
    item_test.cpp
    json_writer_test.cpp
    trace_test.cpp
    trace_writer_test.cpp
    workspace_builder_test.cpp
    workspace_competition_test.cpp
    workspace_test.cpp
  LIBS cranium nlohmann_json::nlohmann_json
  LABELS cranium)

cera_add_gtest(NAME cranium_threaded_tests
  SOURCES
    executor_test.cpp
    workspace_scheduling_test.cpp
  LIBS cranium
  LABELS threaded)

# CRANIUM tests. Those that start threads are in their own executable, labelled "threaded",
# so that the ThreadSanitizer run can select them: ctest -L threaded.
find_package(nlohmann_json REQUIRED)

cera_add_gtest(NAME cranium_tests
  SOURCES
    best_set_test.cpp
    clock_test.cpp
    context_index_test.cpp
    item_pool_test.cpp
    item_store_model_test.cpp
    item_test.cpp
    json_writer_test.cpp
    ordered_queue_test.cpp
    trace_test.cpp
    trace_writer_test.cpp
    workspace_builder_test.cpp
    workspace_competition_test.cpp
    workspace_test.cpp
  LIBS cranium nlohmann_json::nlohmann_json
  LABELS cranium)
# the unit tests of the engine's own data structures (best_set_test.cpp, item_pool_test.cpp) include
# its private headers
target_include_directories(cranium_tests PRIVATE ${CERA_SOURCE_DIR}/src/cranium/src)

cera_add_gtest(NAME cranium_threaded_tests
  SOURCES
    executor_test.cpp
    trace_queue_test.cpp
    workspace_scheduling_test.cpp
  LIBS cranium nlohmann_json::nlohmann_json
  LABELS threaded)

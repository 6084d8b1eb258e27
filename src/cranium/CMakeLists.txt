# CRANIUM: the workspace engine. Knows nothing of robots, MuJoCo or CERA.
add_library(cranium
  src/clock.cpp
  src/context_index.cpp
  src/executor.cpp
  src/free_running_scheduler.cpp
  src/item.cpp
  src/item_store.cpp
  src/json_writer.cpp
  src/producer_names.cpp
  src/rounds_scheduler.cpp
  src/trace.cpp
  src/trace_fields.cpp
  src/trace_queue.cpp
  src/trace_records.cpp
  src/trace_writer.cpp
  src/workspace.cpp
  src/workspace_builder.cpp
  src/workspace_commands.cpp
  src/workspace_competition.cpp
  src/workspace_scheduling.cpp
)
target_include_directories(cranium
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_features(cranium PUBLIC cxx_std_20)
target_link_libraries(cranium PUBLIC Threads::Threads)

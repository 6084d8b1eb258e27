# tracing: the episode trace as files (trace.jsonl.zst in independent zstd frames, or plain
# trace.jsonl, with trace.index.json) and the library that questions it: seeking by time,
# competition records, provenance trees. Knows CRANIUM's trace line format, nothing of robots.
find_package(PkgConfig REQUIRED)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
find_package(nlohmann_json 3 REQUIRED)

add_library(tracing
  src/competition.cpp
  src/item_post.cpp
  src/line_head.cpp
  src/provenance.cpp
  src/trace_file_writer.cpp
  src/trace_index.cpp
  src/trace_reader.cpp
)
target_include_directories(tracing
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(tracing
  PUBLIC cranium
  PRIVATE PkgConfig::ZSTD nlohmann_json::nlohmann_json Threads::Threads)

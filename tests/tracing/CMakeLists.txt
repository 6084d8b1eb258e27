# Tests of src/tracing, one file per source topic. Those that start threads (the file writer's
# thread, the reader's scans, which decompress the next frame on another) are labelled
# "threaded" (in their own program) for the ThreadSanitizer stage.
find_package(PkgConfig REQUIRED)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
find_package(nlohmann_json 3 REQUIRED)

cera_add_gtest(NAME tracing_tests
  SOURCES
    competition_test.cpp
    item_post_test.cpp
    line_head_test.cpp
    provenance_test.cpp
    trace_file_writer_test.cpp
    trace_index_test.cpp
  LIBS tracing PkgConfig::ZSTD nlohmann_json::nlohmann_json
  LABELS tracing)

cera_add_gtest(NAME tracing_threaded_tests
  SOURCES trace_file_writer_threads_test.cpp trace_reader_test.cpp
  LIBS tracing PkgConfig::ZSTD
  LABELS tracing threaded)

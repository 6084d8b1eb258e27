# mcap: a writer of MCAP files (mcap.dev's format specification, written from the spec):
# zstd-compressed chunks with message indexes, and the summary section. No reader: the tests
# check files with an independent one.
find_package(PkgConfig REQUIRED)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
find_package(ZLIB REQUIRED)  # crc32, the checksum MCAP specifies

add_library(mcap_writer src/mcap_writer.cpp)
target_include_directories(mcap_writer PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(mcap_writer PUBLIC cxx_std_20)
target_link_libraries(mcap_writer PRIVATE PkgConfig::ZSTD ZLIB::ZLIB)

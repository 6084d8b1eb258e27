cmake_minimum_required(VERSION 3.25)
project(cera_cranium VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

# CERA_SANITIZER: "" (none), "address" (AddressSanitizer + UndefinedBehaviorSanitizer) or "thread".
set(CERA_SANITIZER "" CACHE STRING "Sanitizer build: '', 'address' (ASan+UBSan) or 'thread' (TSan)")
set_property(CACHE CERA_SANITIZER PROPERTY STRINGS "" address thread)
if(CERA_SANITIZER STREQUAL "address")
  # UBSan's alignment check is off: it was about a fifth of the compile time of a large test
  # file here (medians of 3 without the null checks: 38.9 CPU s with it, 30.7 without), and the
  # code has nothing for it to find: no type punning through pointers, and the item pool
  # checks its blocks' alignment at compile time (src/cranium/src/item_pool.hpp).
  add_compile_options(-fsanitize=address,undefined -fno-sanitize=alignment -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined -fno-sanitize=alignment)
elseif(CERA_SANITIZER STREQUAL "thread")
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
elseif(NOT CERA_SANITIZER STREQUAL "")
  message(FATAL_ERROR "CERA_SANITIZER must be '', 'address' or 'thread', not '${CERA_SANITIZER}'")
endif()
if(NOT CERA_SANITIZER STREQUAL "")
  # Sanitizer trees exist to run the tests: -O1 (the sanitizers' own advice) with line tables
  # compiles faster than -O2 -g (a large test file here: 4.8 s instead of 7.9 s) and still
  # gives stack traces with file and line.
  set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O1 -g1 -DNDEBUG")
  set(CMAKE_C_FLAGS_RELWITHDEBINFO "-O1 -g1 -DNDEBUG")
endif()

add_compile_options(-Wall -Wextra)
# lld, where installed (scripts/setup.sh installs it), links a test program in a quarter of GNU
# ld's CPU time (measured: 0.7 s instead of 2.9 s); a tree links about thirty programs.
include(CheckLinkerFlag)
check_linker_flag(CXX -fuse-ld=lld CERA_HAVE_LLD)
if(CERA_HAVE_LLD)
  add_link_options(-fuse-ld=lld)
endif()
# A unity build (-DCMAKE_UNITY_BUILD=ON, scripts/build.sh's default) compiles each .cpp inside one
# generated file, where GCC takes a class defined in a .cpp for one a header could give several
# translation units, and warns about its anonymous-namespace members. Each .cpp is still in
# exactly one translation unit, so the hazard it warns of does not exist there.
if(CMAKE_UNITY_BUILD AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  add_compile_options(-Wno-subobject-linkage)
endif()

# ccache, where installed, shares objects between build trees (sanitizer and plain builds,
# several helpers' trees); CCACHE_BASEDIR makes its keys independent of the tree's path.
find_program(CERA_CCACHE ccache)
if(CERA_CCACHE)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CMAKE_COMMAND} -E env CCACHE_BASEDIR=${CMAKE_CURRENT_SOURCE_DIR}
      CCACHE_SLOPPINESS=pch_defines,time_macros,include_file_mtime,include_file_ctime ${CERA_CCACHE})
  set(CMAKE_C_COMPILER_LAUNCHER ${CMAKE_CXX_COMPILER_LAUNCHER})
endif()

# The project's root, so that programs and tests find models/ and scenarios/ from a build tree.
set(CERA_SOURCE_DIR "${CMAKE_CURRENT_SOURCE_DIR}")

find_package(Threads REQUIRED)

add_subdirectory(src/cranium)
add_subdirectory(src/tracing)
add_subdirectory(src/mcap)
add_subdirectory(src/cera)
add_subdirectory(src/robots)
add_subdirectory(render)
add_subdirectory(src/experiments)

option(CERA_BUILD_TESTS "Build the GoogleTest suites" ON)
option(CERA_BUILD_BENCH "Build the benchmarks in bench/" ON)
if(CERA_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(CERA_BUILD_BENCH)
  add_subdirectory(bench)
endif()

# libFuzzer targets for the parsers (clang only; configure a tree of its own with
# -DCMAKE_CXX_COMPILER=clang++ -DCERA_SANITIZER=address -DCERA_BUILD_FUZZ=ON: scripts/fuzz.sh).
option(CERA_BUILD_FUZZ "Build the libFuzzer targets in fuzz/ (clang)" OFF)
if(CERA_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()

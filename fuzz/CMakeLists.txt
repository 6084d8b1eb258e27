# libFuzzer targets for the project's parsers (scripts/fuzz.sh builds and runs them). Every
# malformed input must end in the parser's own one-line error; anything else (a crash, a
# sanitizer report, another exception type, a message on several lines) is a finding.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "CERA_BUILD_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
endif()
if(NOT CERA_SANITIZER STREQUAL "address")
  message(WARNING "CERA_BUILD_FUZZ without -DCERA_SANITIZER=address: memory errors go unseen")
endif()

# Coverage feedback from the libraries that hold the parsers (the rest is only sanitized).
foreach(parser_library robots experiments)
  target_compile_options(${parser_library} PRIVATE -fsanitize=fuzzer-no-link)
endforeach()

function(cera_add_fuzzer name source)
  add_executable(${name} ${source})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer-no-link)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${name} PRIVATE ${ARGN})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE CERA_SOURCE_DIR="${CERA_SOURCE_DIR}")
endfunction()

cera_add_fuzzer(fuzz_scenario scenario_fuzz.cpp experiments)
cera_add_fuzzer(fuzz_map map_fuzz.cpp robots)
# the sweep parser joins once it exists (src/experiments: its header and its sources)
file(GLOB sweep_sources "${CERA_SOURCE_DIR}/src/experiments/src/sweep*.cpp")
if(EXISTS "${CERA_SOURCE_DIR}/src/experiments/include/experiments/sweep.hpp" AND sweep_sources)
  cera_add_fuzzer(fuzz_sweep sweep_fuzz.cpp experiments)
endif()

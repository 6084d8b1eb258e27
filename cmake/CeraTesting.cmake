# cera_add_gtest(NAME <target> SOURCES <files...> LIBS <targets...> [LABELS <labels...>] [TIMEOUT <s>])
# Builds one GoogleTest executable and registers each of its tests with CTest; the target
# cera_tests_<label> depends on every such executable with that label.
include(GoogleTest)

# Test code is compiled for build time, not speed: the code under test lives in the libraries
# (built -O2). -O1 -g1 and a precompiled GoogleTest header roughly halve a test file's compile
# time, which is most of the test command's wall time on a 2-core CI machine.
set(CERA_TEST_COMPILE_OPTIONS $<$<CONFIG:RelWithDebInfo>:-O1 -g1>)
# The precompiled header is built once per tree and reused by every test program (each program
# compiling its own took 5-7 CPU seconds, 15 times per tree); the flags that shape it are the
# ones every test program gets.
if(NOT TARGET cera_gtest_pch)
  file(WRITE "${CMAKE_BINARY_DIR}/cera_gtest_pch.cpp" "// builds the precompiled GoogleTest header\n")
  add_library(cera_gtest_pch OBJECT "${CMAKE_BINARY_DIR}/cera_gtest_pch.cpp")
  target_link_libraries(cera_gtest_pch PRIVATE GTest::gtest)
  target_compile_definitions(cera_gtest_pch PRIVATE CERA_SOURCE_DIR="${CERA_SOURCE_DIR}")
  target_compile_options(cera_gtest_pch PRIVATE ${CERA_TEST_COMPILE_OPTIONS})
  target_precompile_headers(cera_gtest_pch PRIVATE <gtest/gtest.h>)
endif()

function(cera_add_gtest)
  cmake_parse_arguments(T "" "NAME;TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 300)
  endif()
  add_executable(${T_NAME} ${T_SOURCES})
  target_link_libraries(${T_NAME} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${T_NAME} PRIVATE CERA_SOURCE_DIR="${CERA_SOURCE_DIR}")
  target_compile_options(${T_NAME} PRIVATE ${CERA_TEST_COMPILE_OPTIONS})
  target_precompile_headers(${T_NAME} REUSE_FROM cera_gtest_pch)
  # cera_tests_<label> builds every test program with that label (the sanitizer stages of
  # scripts/run_tests.sh build only what they run: cmake --build ... --target cera_tests_threaded)
  foreach(label ${T_LABELS})
    if(NOT TARGET cera_tests_${label})
      add_custom_target(cera_tests_${label})
    endif()
    add_dependencies(cera_tests_${label} ${T_NAME})
  endforeach()
  gtest_discover_tests(${T_NAME}
    WORKING_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}"
    DISCOVERY_TIMEOUT 120
    PROPERTIES TIMEOUT ${T_TIMEOUT})
  # The labels are set by a CTest script run after the discovered tests are added: passed
  # through gtest_discover_tests' PROPERTIES, a list loses all but its first element (CMake
  # 3.25 expands it unquoted twice), and "-L threaded" silently selected too few tests.
  set(label_script "${CMAKE_CURRENT_BINARY_DIR}/${T_NAME}_labels.cmake")
  file(WRITE "${label_script}"
    "if(DEFINED ${T_NAME}_TESTS)\n"
    "  set_tests_properties(\${${T_NAME}_TESTS} PROPERTIES LABELS \"${T_LABELS}\")\n"
    "endif()\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES "${label_script}")
endfunction()

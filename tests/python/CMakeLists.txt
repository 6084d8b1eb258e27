# The Python package's pytest suites (label python): one CTest test per file, run by the Python
# the package is built for, importing the package from this build tree.
# CERA_BINARY: the program, for tests that compare cera.run with `cera run`
# CERA_BUILD_DIR, CERA_CMAKE: for the test of `cmake --install` (test_install.py)
set(python_env "PYTHONPATH=${CMAKE_BINARY_DIR}/python" "CERA_BINARY=$<TARGET_FILE:cera_cli>"
    "CERA_BUILD_DIR=${CMAKE_BINARY_DIR}" "CERA_CMAKE=${CMAKE_COMMAND}")
if(CERA_SANITIZER STREQUAL "address")
  # The extension is instrumented, python3 is not: ASan's runtime must be loaded first, and
  # libstdc++ with it (else ASan's __cxa_throw interceptor finds no real one and aborts at the
  # first C++ exception). Python's own allocations are still live at its exit, which
  # LeakSanitizer would report as leaks.
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so
                  OUTPUT_VARIABLE asan_runtime OUTPUT_STRIP_TRAILING_WHITESPACE)
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libstdc++.so.6
                  OUTPUT_VARIABLE cxx_runtime OUTPUT_STRIP_TRAILING_WHITESPACE)
  list(APPEND python_env "LD_PRELOAD=${asan_runtime} ${cxx_runtime}" "ASAN_OPTIONS=detect_leaks=0:strict_string_checks=1")
endif()
file(GLOB python_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.py)
foreach(file ${python_tests})
  get_filename_component(name ${file} NAME_WE)
  add_test(NAME python.${name}
    COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${file}
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(python.${name} PROPERTIES LABELS python TIMEOUT 900 ENVIRONMENT "${python_env}")
endforeach()

find_package(GTest REQUIRED)
include(${CERA_SOURCE_DIR}/cmake/CeraTesting.cmake)

# Test-side helpers (cera_test_support: a PNG reader, the libraries a process has mapped)
add_subdirectory(support)

# One folder per module, mirroring src/ (and render/).
foreach(module cranium tracing cera robots render experiments)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt")
    add_subdirectory(${module})
  endif()
endforeach()
# MCAP files read back by an independent reader (label mcap)
add_subdirectory(mcap)
# the report pages in headless chromium (label browser)
add_subdirectory(browser)
# issue 7's overload and limit tests (label overload)
if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/overload/CMakeLists.txt")
  add_subdirectory(overload)
endif()
# the README's Slurm job array on a one-node cluster started here (label slurm; skipped, with the
# reason, where the daemons cannot start)
add_subdirectory(slurm)

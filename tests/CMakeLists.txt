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
# issue 7's overload and limit tests (label overload)
if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/overload/CMakeLists.txt")
  add_subdirectory(overload)
endif()

# Benchmarks print their figures; they are programs, not tests.
foreach(module cranium robots render cera experiments)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt")
    add_subdirectory(${module})
  endif()
endforeach()

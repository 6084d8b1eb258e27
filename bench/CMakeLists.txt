# Benchmarks print their figures; they are programs, not tests. Target cera_benchmarks builds
# them all (the test command's opt-in "program" stage builds the program and the benchmarks).
add_custom_target(cera_benchmarks)
foreach(module cranium robots render cera experiments)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt")
    add_subdirectory(${module})
    get_property(module_targets DIRECTORY ${module} PROPERTY BUILDSYSTEM_TARGETS)
    if(module_targets)
      add_dependencies(cera_benchmarks ${module_targets})
    endif()
  endif()
endforeach()

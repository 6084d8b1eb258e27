# The sensory-motor services interface: header-only, so that src/robots can implement it
# without linking the cognitive layers.
add_library(cera_services INTERFACE)
target_include_directories(cera_services INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(cera_services INTERFACE cranium)

find_package(Eigen3 REQUIRED NO_MODULE)

# cera_add_part(<target> <folder> <links...>): one static library per layer folder, so each
# layer builds and tests on its own. `cera` is the whole architecture.
function(cera_add_part target folder)
  file(GLOB_RECURSE part_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.cpp)
  list(FILTER part_sources EXCLUDE REGEX "/core/models/")  # the cognitive models: below
  if(NOT part_sources)
    return()
  endif()
  add_library(${target} STATIC ${part_sources})
  target_include_directories(${target} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                       PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${target} PUBLIC ${ARGN})
endfunction()

cera_add_part(cera_content content cera_services cranium Eigen3::Eigen)  # payload types
cera_add_part(cera_physical physical cera_content)                      # physical layer
cera_add_part(cera_mission mission cera_content)                        # mission-specific layer
cera_add_part(cera_core core cera_physical cera_mission)                # core layer and agent
# The built-in cognitive models, one file each (a new file joins without editing this list).
# Each registers itself at start-up and nothing refers to it, so the linker would drop every
# model file from a static library: `cera` links the models' library whole into each program.
file(GLOB model_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/core/models/*.cpp)
add_library(cera_models STATIC ${model_sources})
target_link_libraries(cera_models PUBLIC cera_core)
add_library(cera INTERFACE)
target_link_libraries(cera INTERFACE cera_core "$<LINK_LIBRARY:WHOLE_ARCHIVE,cera_models>")

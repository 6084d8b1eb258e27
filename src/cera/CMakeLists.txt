# The sensory-motor services interface: header-only, so that src/robots can implement it
# without linking the cognitive layers.
add_library(cera_services INTERFACE)
target_include_directories(cera_services INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(cera_services INTERFACE cranium)

# The CERA layers (filled in by the CERA issue).

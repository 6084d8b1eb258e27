# Test-side helpers shared by tests/render and tests/experiments (library cera_test_support):
# reading PNG files back through libpng (no OpenCV imgcodecs, which would load ~200 shared
# libraries into every test process) and listing the libraries a process has mapped.
find_package(OpenCV REQUIRED COMPONENTS core)
find_package(PNG REQUIRED)

add_library(cera_test_support STATIC png_file.cpp process_maps.cpp)
target_include_directories(cera_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cera_test_support PUBLIC opencv_core PRIVATE PNG::PNG)

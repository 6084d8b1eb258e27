# The Python package `cera` (python/cera/) and its extension cera._cera (pybind11), built against
# Debian's /usr/bin/python3 whatever python3 comes first on PATH. The package is assembled in
# <build>/python/cera, so `PYTHONPATH=<build>/python` imports it from a build tree.
set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the cera package is built for")
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module Development.Embed)
find_package(pybind11 2.10 CONFIG REQUIRED)

# The extension is a shared object: every static library it links must be position-independent.
set_target_properties(cranium tracing mcap_writer cera_content cera_physical cera_mission cera_core cera_models
                      robots experiments PROPERTIES POSITION_INDEPENDENT_CODE ON)

set(CERA_PYTHON_PACKAGE_DIR ${CMAKE_CURRENT_BINARY_DIR}/cera)

# Cognitive models in Python (src/python_models.hpp): in the extension, and in the program, which
# embeds the interpreter (libpython) for `--model python:FILE.py:CLASS`.
add_library(cera_python_models STATIC src/python_models.cpp)
target_include_directories(cera_python_models PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(cera_python_models PUBLIC cera pybind11::headers Python3::Module)
set_target_properties(cera_python_models PROPERTIES POSITION_INDEPENDENT_CODE ON CXX_VISIBILITY_PRESET hidden)
# the program finds the package where the build assembles it
target_compile_definitions(cera_python_models PRIVATE CERA_PYTHON_PACKAGE_PARENT="${CMAKE_CURRENT_BINARY_DIR}")
target_link_libraries(cera_cli PRIVATE cera_python_models pybind11::embed)
target_compile_definitions(cera_cli PRIVATE CERA_WITH_PYTHON)
add_dependencies(cera_cli cera_python_files)  # the package the program's Python models import

pybind11_add_module(cera_python MODULE src/cera_module.cpp)
target_link_libraries(cera_python PRIVATE experiments cera_python_models)
set_target_properties(cera_python PROPERTIES OUTPUT_NAME _cera LIBRARY_OUTPUT_DIRECTORY ${CERA_PYTHON_PACKAGE_DIR})

# the package's Python files beside the extension (copied at build time: an edit needs a build)
file(GLOB cera_python_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cera/*.py)
set(cera_python_copies)
foreach(file ${cera_python_files})
  get_filename_component(name ${file} NAME)
  add_custom_command(OUTPUT ${CERA_PYTHON_PACKAGE_DIR}/${name}
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${file} ${CERA_PYTHON_PACKAGE_DIR}/${name}
    DEPENDS ${file})
  list(APPEND cera_python_copies ${CERA_PYTHON_PACKAGE_DIR}/${name})
endforeach()
add_custom_target(cera_python_files ALL DEPENDS ${cera_python_copies})
add_dependencies(cera_python cera_python_files)

# `cmake --install BUILD [--prefix P]`: the package into P/${CERA_PYTHON_INSTALL_DIR}/cera (by
# default Debian's layout, lib/python3/dist-packages, which /usr/bin/python3 searches under
# /usr and /usr/local), with the video module beside the extension (the package points
# CERA_RENDER_VIDEO_MODULE at it). The scenarios and worlds stay where the build found them
# (this checkout's scenarios/ and models/), as for the program.
set(CERA_PYTHON_INSTALL_DIR "lib/python3/dist-packages" CACHE STRING
    "Where `cmake --install` puts the cera package, under the prefix")
install(FILES ${cera_python_files} DESTINATION ${CERA_PYTHON_INSTALL_DIR}/cera COMPONENT python)
install(TARGETS cera_python LIBRARY DESTINATION ${CERA_PYTHON_INSTALL_DIR}/cera COMPONENT python)
install(TARGETS render_video_module LIBRARY DESTINATION ${CERA_PYTHON_INSTALL_DIR}/cera COMPONENT python)

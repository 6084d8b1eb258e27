# render_bench: milliseconds per frame for render, read-back, overlays and encode, and the CPU
# time per frame, in the office world at 640x480, for the defaults and the alternatives.
add_executable(render_bench render_bench.cpp)
target_link_libraries(render_bench PRIVATE render)
add_dependencies(render_bench render_video_module)  # loaded by the first Recorder
target_compile_definitions(render_bench PRIVATE CERA_SOURCE_DIR="${CERA_SOURCE_DIR}")

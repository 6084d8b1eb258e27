# render tests. Two executables: the pieces that never render (chase camera, frame schedule,
# map.png, coverage.png, PNG files, Recorder without its video module), and everything that
# renders, kept apart because MuJoCo resolves GL entry points once per process.
find_package(OpenCV REQUIRED COMPONENTS core imgproc videoio)

# links no GL, no imgcodecs, no videoio, and never loads the video module: loaded_libraries_test
# checks that in its own process
cera_add_gtest(NAME render_image_tests
  SOURCES sanitizer_suppressions.cpp test_world.cpp chase_camera_test.cpp coverage_png_test.cpp
          frame_schedule_test.cpp loaded_libraries_test.cpp map_png_test.cpp map_error_png_test.cpp mp4_boxes_test.cpp png_file_test.cpp
          video_module_test.cpp
  LIBS render cera_test_support opencv_core opencv_imgproc
  LABELS render)
target_include_directories(render_image_tests PRIVATE ${CERA_SOURCE_DIR}/render/src)  # detail::write_png

cera_add_gtest(NAME render_gl_tests
  SOURCES test_world.cpp sanitizer_suppressions.cpp frame_overlay_test.cpp recorder_test.cpp scene_decorations_test.cpp
          scene_renderer_test.cpp video_file_test.cpp video_module_loaded_test.cpp
  LIBS render cera_test_support opencv_core opencv_imgproc opencv_videoio
  LABELS render threaded)
add_dependencies(render_gl_tests render_video_module)  # every test here records through it
target_compile_definitions(render_gl_tests PRIVATE CERA_RENDER_VIDEO_MODULE_FILE="$<TARGET_FILE:render_video_module>")

# the encoder thread alone, linked with the video backend (no GL: no context is made)
cera_add_gtest(NAME render_encode_tests
  SOURCES sanitizer_suppressions.cpp encode_thread_test.cpp
  LIBS render_video cera_test_support opencv_core opencv_videoio
  LABELS render threaded)

# which quads of an infinite floor the video draws (no GL context: the culling's geometry only)
cera_add_gtest(NAME render_culling_tests
  SOURCES sanitizer_suppressions.cpp floor_culling_test.cpp
  LIBS render_video
  LABELS render)

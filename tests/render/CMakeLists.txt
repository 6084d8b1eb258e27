# render tests. Two executables: the GL-free pieces (chase camera, frame schedule, map.png and
# coverage.png), and everything that renders, kept apart because MuJoCo resolves GL entry points
# once per process.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio)

cera_add_gtest(NAME render_image_tests
  SOURCES sanitizer_suppressions.cpp chase_camera_test.cpp coverage_png_test.cpp frame_schedule_test.cpp
          map_png_test.cpp
  LIBS render opencv_core opencv_imgproc opencv_imgcodecs
  LABELS render)

cera_add_gtest(NAME render_gl_tests
  SOURCES test_world.cpp sanitizer_suppressions.cpp frame_overlay_test.cpp recorder_test.cpp scene_decorations_test.cpp
          scene_renderer_test.cpp video_file_test.cpp
  LIBS render opencv_core opencv_imgproc opencv_videoio
  LABELS render threaded)

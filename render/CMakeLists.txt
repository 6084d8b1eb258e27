# render: the off-screen OSMesa renderer (render thread, chase camera, sonar cones, bumper
# lights, map inset and text overlays, H.264 MP4 writer) and the end-of-episode map.png and
# coverage.png writers (PNG through libpng).
find_package(mujoco REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc videoio)
find_package(PNG REQUIRED)
find_path(OSMESA_INCLUDE_DIR GL/osmesa.h REQUIRED)
find_library(OSMESA_LIBRARY OSMesa REQUIRED)

add_library(render
  src/chase_camera.cpp
  src/coverage_png.cpp
  src/frame_layout.cpp
  src/frame_overlay.cpp
  src/frame_schedule.cpp
  src/frame_validation.cpp
  src/image_files.cpp
  src/map_drawing.cpp
  src/map_png.cpp
  src/mujoco_handles.cpp
  src/osmesa_context.cpp
  src/recorder.cpp
  src/scene_decorations.cpp
  src/scene_renderer.cpp
  src/video_file.cpp)
target_include_directories(render
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src ${OSMESA_INCLUDE_DIR})
target_link_libraries(render
  PUBLIC mujoco::mujoco
  PRIVATE ${OSMESA_LIBRARY} opencv_core opencv_imgproc opencv_videoio PNG::PNG Threads::Threads)

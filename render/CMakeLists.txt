# render, in two parts, so that only a process that records a video loads OSMesa and FFmpeg
# (and LLVM behind llvmpipe): together about 250 shared libraries and 0.3 s of start-up per
# process, which every test program paid whether it recorded or not.
#
# - render: the library users link. The end-of-episode images (map.png, coverage.png, line
#   plots; PNG through libpng) and render::Recorder, which checks its options and frames and
#   forwards to the video module, loaded with dlopen() by the first Recorder of a process.
#   Links opencv_core/imgproc, libpng, dl and MuJoCo only.
# - render_video: the recorder backend behind it (render thread, scene renderer, OSMesa context,
#   decorations, overlays, H.264 writer (libavformat, libx264), MuJoCo GL handles), static and position-independent;
#   render_video_module (libcera_render_video.so) is the MODULE made from it, exporting one
#   factory (src/recorder_backend.hpp).
# A target that records must make the module build too: add_dependencies(<target>
# render_video_module). `render` itself cannot (the module links it: a cycle).
find_package(mujoco REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc)
find_package(PkgConfig REQUIRED)
pkg_check_modules(FFMPEG REQUIRED IMPORTED_TARGET libavformat libavcodec libavutil libswscale)
find_package(PNG REQUIRED)
find_path(OSMESA_INCLUDE_DIR GL/osmesa.h REQUIRED)
find_library(OSMESA_LIBRARY OSMesa REQUIRED)

add_library(render STATIC
  src/chase_camera.cpp
  src/coverage_png.cpp
  src/frame_schedule.cpp
  src/frame_validation.cpp
  src/image_files.cpp
  src/map_drawing.cpp
  src/map_error_png.cpp
  src/map_png.cpp
  src/model_bindings.cpp
  src/mp4_boxes.cpp
  src/recorder.cpp
  src/video_module.cpp)
target_include_directories(render
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(render
  PUBLIC mujoco::mujoco
  PRIVATE opencv_core opencv_imgproc PNG::PNG ${CMAKE_DL_LIBS})
# the module this build makes; CERA_RENDER_VIDEO_MODULE in the environment overrides it
set_source_files_properties(src/video_module.cpp PROPERTIES
  COMPILE_DEFINITIONS "CERA_RENDER_VIDEO_MODULE_PATH=\"$<TARGET_FILE:render_video_module>\"")
set_target_properties(render PROPERTIES POSITION_INDEPENDENT_CODE ON)  # linked into the module

add_library(render_video STATIC
  src/video/encode_thread.cpp
  src/video/floor_culling.cpp
  src/video/frame_layout.cpp
  src/video/frame_overlay.cpp
  src/video/mujoco_handles.cpp
  src/video/osmesa_context.cpp
  src/video/scene_decorations.cpp
  src/video/scene_renderer.cpp
  src/video/video_file.cpp
  src/video/video_recorder.cpp)
target_include_directories(render_video
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR}/src/video
  PRIVATE ${OSMESA_INCLUDE_DIR})
target_link_libraries(render_video
  PUBLIC render opencv_core opencv_imgproc
  PRIVATE ${OSMESA_LIBRARY} PkgConfig::FFMPEG Threads::Threads)

add_library(render_video_module MODULE src/video/module_entry.cpp)
target_link_libraries(render_video_module PRIVATE render_video)
# one export, the factory: the copies of render's code inside stay the module's own
target_link_options(render_video_module PRIVATE -Wl,--exclude-libs,ALL)
set_target_properties(render_video_module PROPERTIES OUTPUT_NAME cera_render_video)
set_target_properties(render_video render_video_module PROPERTIES
  POSITION_INDEPENDENT_CODE ON CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

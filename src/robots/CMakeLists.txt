# The MuJoCo side of the test bed: worlds (MJCF and floor plans), the Pioneer 3DX sensor and
# motor services with their noise models, the physics loop, and ground truth for metrics.
find_package(mujoco REQUIRED)

find_package(ZLIB REQUIRED)

add_library(robots
  src/building_files.cpp
  src/building_generator.cpp
  src/building_layout.cpp
  src/building_reachability.cpp
  src/building_speckle.cpp
  src/bumper_array.cpp
  src/geom_footprint.cpp
  src/grey_image.cpp
  src/ground_truth.cpp
  src/input_file.cpp
  src/map_world.cpp
  src/map_yaml.cpp
  src/motor.cpp
  src/mujoco_handlers.cpp
  src/noise.cpp
  src/odometry.cpp
  src/physics_loop.cpp
  src/png_file.cpp
  src/robot_model.cpp
  src/sensor_exchange.cpp
  src/simulation.cpp
  src/sonar_array.cpp
  src/static_walls.cpp
  src/surface_normal.cpp
  src/validation.cpp
  src/wall_pool.cpp
  src/world.cpp
)
target_include_directories(robots
  PUBLIC
    ${CMAKE_CURRENT_SOURCE_DIR}/include
    # header-only parts of the CERA services interface and of CRANIUM (TimeMs, Random); the
    # cranium library itself is not linked
    $<TARGET_PROPERTY:cera_services,INTERFACE_INCLUDE_DIRECTORIES>
    ${CERA_SOURCE_DIR}/src/cranium/include
  PRIVATE
    ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(robots
  PUBLIC mujoco::mujoco Threads::Threads
  PRIVATE ZLIB::ZLIB)
# where the robot and the shared scene live, for worlds generated from floor plans
target_compile_definitions(robots PRIVATE ROBOTS_MODELS_DIR="${CERA_SOURCE_DIR}/models/mjcf")

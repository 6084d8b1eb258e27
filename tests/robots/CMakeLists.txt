# Tests of src/robots, one file per source topic; all labelled "robots" (ctest -L robots).
# The threaded ones also carry "threaded" (run them under -DCERA_SANITIZER=thread too).
cera_add_gtest(NAME robots_test
  SOURCES
    building_generator_test.cpp
    bumper_array_test.cpp
    ground_truth_test.cpp
    input_file_test.cpp
    map_world_test.cpp
    map_yaml_test.cpp
    motor_test.cpp
    mujoco_handlers_test.cpp
    noise_test.cpp
    odometry_test.cpp
    robot_model_test.cpp
    simulation_test.cpp
    sonar_array_test.cpp
    surface_normal_test.cpp
    wall_pool_test.cpp
    world_test.cpp
  LIBS robots
  LABELS robots)

cera_add_gtest(NAME robots_physics_loop_test
  SOURCES physics_loop_test.cpp
  LIBS robots
  LABELS robots threaded)

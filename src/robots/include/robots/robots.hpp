#pragma once
// The robots library: the Pioneer 3DX in MuJoCo for the CERA sensory-motor services layer.
#include "robots/errors.hpp"
#include "robots/ground_truth.hpp"
#include "robots/map_world.hpp"
#include "robots/noise.hpp"
#include "robots/physics_loop.hpp"
#include "robots/pose.hpp"
#include "robots/robot_config.hpp"
#include "robots/simulation.hpp"
#include "robots/world.hpp"

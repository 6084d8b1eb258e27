#pragma once
// Errors raised by MuJoCo itself. The robots library replaces MuJoCo's error handler (which
// would write MUJOCO_LOG.TXT, wait for Enter and exit) with one that throws this, and its
// warning handler with one that records the warning for the episode's result.
#include <stdexcept>
#include <string>

namespace robots {

class MujocoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Installs the handlers (once per process; every robots entry point calls it). Call it
// yourself before using MuJoCo directly in a program that links robots.
void install_mujoco_handlers();

}  // namespace robots

#pragma once
// MuJoCo's error and warning handlers, replaced once per process (robots/errors.hpp).
// Warnings are recorded per thread: MuJoCo calls the handler on the thread that ran into it,
// so each Simulation collects its own from the thread that steps it.
#include <mutex>
#include <string>
#include <vector>

namespace robots::detail {

// Warnings recorded on this thread since the last call.
std::vector<std::string> take_thread_warnings();

// MuJoCo's XML loader and compiler keep global state: load one model at a time.
std::mutex& mujoco_loader_mutex();

// MuJoCo messages span lines; error messages in this project are one line.
std::string one_line(std::string text);

}  // namespace robots::detail

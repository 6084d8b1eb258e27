#include "mujoco_handles.hpp"

#include <cstdio>
#include <mutex>
#include <stdexcept>
#include <string>

namespace render::detail {
namespace {

[[noreturn]] void throw_mujoco_error(const char* message) {
  throw std::runtime_error(std::string("MuJoCo error: ") + message);
}

void print_mujoco_warning(const char* message) { std::fprintf(stderr, "MuJoCo warning: %s\n", message); }

}  // namespace

void ensure_mujoco_handlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    if (mju_user_error == nullptr) mju_user_error = throw_mujoco_error;
    if (mju_user_warning == nullptr) mju_user_warning = print_mujoco_warning;
  });
}

}  // namespace render::detail

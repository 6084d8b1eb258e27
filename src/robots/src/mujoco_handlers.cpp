#include "mujoco_handlers.hpp"

#include <mujoco/mujoco.h>

#include "robots/errors.hpp"

namespace robots {
namespace {

thread_local std::vector<std::string> thread_warnings;

// MuJoCo's default handler writes MUJOCO_LOG.TXT, waits for Enter and exits; this one must
// not return, so it throws.
[[noreturn]] void throw_mujoco_error(const char* message) {
  throw MujocoError("MuJoCo error: " + detail::one_line(message ? message : ""));
}

void record_mujoco_warning(const char* message) {
  thread_warnings.push_back(detail::one_line(message ? message : ""));
}

}  // namespace

void install_mujoco_handlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    mju_user_error = throw_mujoco_error;
    mju_user_warning = record_mujoco_warning;
  });
}

namespace detail {

std::vector<std::string> take_thread_warnings() {
  std::vector<std::string> taken;
  taken.swap(thread_warnings);
  return taken;
}

std::mutex& mujoco_loader_mutex() {
  static std::mutex mutex;
  return mutex;
}

std::string one_line(std::string text) {
  for (char& c : text) {
    if (c == '\n' || c == '\r' || c == '\t') c = ' ';
  }
  // collapse runs of spaces and trim
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    if (c == ' ' && (out.empty() || out.back() == ' ')) continue;
    out.push_back(c);
  }
  while (!out.empty() && out.back() == ' ') out.pop_back();
  return out;
}

}  // namespace detail
}  // namespace robots

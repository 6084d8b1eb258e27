// The `cera` program (experiments/cli.hpp). SIGINT and SIGTERM ask the running episode to stop
// at its next cycle; it then writes what it has (status interrupted). In `cera sweep` and
// `cera compare` they ask the sweep to stop: it forwards one SIGTERM to each running episode's
// process and waits for them. A second signal kills.
#include <atomic>
#include <csignal>
#include <iostream>

#include "experiments/cli.hpp"

namespace {

std::atomic<bool> stop_requested{false};
static_assert(std::atomic<bool>::is_always_lock_free, "the signal handler needs a lock-free flag");

extern "C" void request_stop(int) { stop_requested.store(true); }

void install_stop_handlers() {
  struct sigaction action{};
  action.sa_handler = request_stop;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESETHAND;  // the next signal gets the default action
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

}  // namespace

int main(int argc, char** argv) {
  install_stop_handlers();
  const std::vector<std::string> args(argv + 1, argv + argc);
  return experiments::run_cli(args, std::cout, std::cerr, &stop_requested);
}

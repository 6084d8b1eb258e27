// The `cera` program (experiments/cli.hpp). SIGINT, SIGTERM and SIGHUP ask the running episode to
// stop at its next cycle; it then writes what it has (status interrupted). A second one asks it
// to hurry (the video is dropped rather than finished), but metrics.json is still written: no
// signal of these three kills the program. In `cera sweep` and `cera compare` they ask the sweep
// to stop: it forwards a SIGTERM to each running episode's process (a second signal forwards a
// second one) and waits for them.
#include <atomic>
#include <csignal>
#include <iostream>

#include "experiments/cli.hpp"
#ifdef CERA_WITH_PYTHON
#include "python_models.hpp"  // python/src: models named python:FILE.py:CLASS
#endif

namespace {

std::atomic<bool> stop_requested{false};
std::atomic<bool> hurry_requested{false};
static_assert(std::atomic<bool>::is_always_lock_free, "the signal handler needs lock-free flags");

extern "C" void request_stop(int) {
  if (stop_requested.exchange(true)) hurry_requested.store(true);
}

void install_stop_handlers() {
  struct sigaction action{};
  action.sa_handler = request_stop;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART;
  for (int signal : {SIGINT, SIGTERM, SIGHUP}) sigaction(signal, &action, nullptr);
  // a file-size limit (ulimit -f, a batch system's) makes writes fail with EFBIG, reported as an
  // I/O error, instead of killing the program before it can say so
  std::signal(SIGXFSZ, SIG_IGN);
}

}  // namespace

int main(int argc, char** argv) {
  install_stop_handlers();
#ifdef CERA_WITH_PYTHON
  cera_python::add_python_family(true);  // the interpreter starts when a Python model is first named
#endif
  const std::vector<std::string> args(argv + 1, argv + argc);
  const int code = experiments::run_cli(args, std::cout, std::cerr, &stop_requested, &hurry_requested);
#ifdef CERA_WITH_PYTHON
  cera_python::finish_embedded();
#endif
  return code;
}

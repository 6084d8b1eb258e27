#include "process.hpp"

#include <fcntl.h>
#include <pthread.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace experiments::detail {

std::string ProcessExit::describe() const {
  if (signal == 0) return "exit code " + std::to_string(exit_code);
  const char* abbrev = sigabbrev_np(signal);
  return "killed by signal " + std::to_string(signal) + (abbrev ? " (SIG" + std::string(abbrev) + ")" : "");
}

pid_t start_process(const std::filesystem::path& program, const std::vector<std::string>& args,
                    const std::filesystem::path& log) {
  // everything the child needs is prepared before fork: after it, only async-signal-safe calls
  std::vector<std::string> strings{program.string()};
  strings.insert(strings.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& s : strings) argv.push_back(s.data());
  argv.push_back(nullptr);
  const std::string program_path = program.string();
  const std::string log_path = log.string();
  const pid_t parent = getpid();

  // A stop forwarded to the child before it runs the program must not reach the handler it
  // inherits (the sweep's own, which would swallow it): the three signals stay blocked until
  // their default action is restored, and a stop that came meanwhile then ends the child.
  sigset_t stops, caller_mask;
  sigemptyset(&stops);
  sigaddset(&stops, SIGINT);
  sigaddset(&stops, SIGTERM);
  sigaddset(&stops, SIGHUP);
  pthread_sigmask(SIG_BLOCK, &stops, &caller_mask);
  const pid_t pid = fork();
  if (pid < 0) {
    const int error = errno;
    pthread_sigmask(SIG_SETMASK, &caller_mask, nullptr);
    throw std::runtime_error("cannot start " + program_path + ": " + std::strerror(error));
  }
  if (pid == 0) {
    setpgid(0, 0);
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (getppid() != parent) _exit(127);  // the sweep died before the line above
    signal(SIGINT, SIG_DFL);
    signal(SIGTERM, SIG_DFL);
    signal(SIGHUP, SIG_DFL);
    sigprocmask(SIG_SETMASK, &caller_mask, nullptr);
    const int fd = open(log_path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
    if (fd >= 0) {
      dup2(fd, STDOUT_FILENO);
      dup2(fd, STDERR_FILENO);
    }
    const int null_fd = open("/dev/null", O_RDONLY);
    if (null_fd >= 0) dup2(null_fd, STDIN_FILENO);
    execv(program_path.c_str(), argv.data());
    const char message[] = "cera sweep: cannot execute the episode's program\n";
    [[maybe_unused]] const ssize_t written = write(STDERR_FILENO, message, sizeof message - 1);
    _exit(127);
  }
  pthread_sigmask(SIG_SETMASK, &caller_mask, nullptr);
  setpgid(pid, pid);  // also from the parent, so that the group exists before any kill
  return pid;
}

std::optional<ProcessExit> poll_process(pid_t pid) {
  int status = 0;
  pid_t r;
  do {
    r = waitpid(pid, &status, WNOHANG);
  } while (r < 0 && errno == EINTR);
  if (r == 0) return std::nullopt;
  if (r < 0) return ProcessExit{127, 0};  // not our child any more: treat as failed
  if (WIFSIGNALED(status)) return ProcessExit{0, WTERMSIG(status)};
  return ProcessExit{WEXITSTATUS(status), 0};
}

}  // namespace experiments::detail

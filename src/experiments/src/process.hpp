#pragma once
// Child processes of a sweep: each episode is a `cera run` of its own, so that a crash in it
// (a segfault in a user's model) ends that process alone.
#include <sys/types.h>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace experiments::detail {

struct ProcessExit {
  int exit_code = 0;      // when it exited
  int signal = 0;         // > 0: killed by this signal
  std::string describe() const;  // "exit code 3", "killed by signal 11 (SIGSEGV)"
};

// Starts `program` with `args` (without the program name), stdout and stderr appended to `log`,
// in a process group of its own (a terminal's Ctrl-C reaches the sweep alone, which forwards
// one stop to each episode) and killed with SIGTERM if the sweep dies. Throws
// std::runtime_error when the process cannot be created.
pid_t start_process(const std::filesystem::path& program, const std::vector<std::string>& args,
                    const std::filesystem::path& log);

// The exit of `pid` if it has ended (reaping it), else nothing. Does not block.
std::optional<ProcessExit> poll_process(pid_t pid);

}  // namespace experiments::detail

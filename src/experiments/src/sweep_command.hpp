#pragma once
// `cera sweep` and `cera compare` (experiments/cli.hpp): the commands around run_sweep.
#include <atomic>
#include <ostream>

#include "experiments/cli.hpp"

namespace experiments::detail {

// `stop` and `hurry` as SweepOptions takes them.
int run_sweep_command(const CommandLine& command, std::ostream& out, std::ostream& err, const std::atomic<bool>* stop,
                      const std::atomic<bool>* hurry = nullptr);
int run_compare_command(const CommandLine& command, std::ostream& out, std::ostream& err, const std::atomic<bool>* stop,
                        const std::atomic<bool>* hurry = nullptr);

}  // namespace experiments::detail

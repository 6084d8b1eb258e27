#pragma once
// `cera trace` and `cera export` (cli.hpp): questions to an episode's trace, and its MCAP.
#include <ostream>
#include <string>
#include <vector>

namespace experiments::detail {

// `args` without "trace" / "export". Return the exit code: 0, or 2 for bad input (a bad
// argument, a missing or truncated trace or index), with a one-line message on `err`.
int run_trace_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);
int run_export_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

}  // namespace experiments::detail

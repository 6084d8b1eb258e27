#pragma once
// `cera report DIR` (cli.hpp): writes DIR/report.html for an episode folder, or for a sweep or
// comparison folder (one with sweep.xml).
#include <ostream>
#include <string>
#include <vector>

namespace experiments::detail {

// `args` without "report". Returns 0, 2 for bad input (no such folder, not an episode or sweep
// folder, a truncated trace) with a one-line message on `err`, 3 if the page cannot be written.
int run_report_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

}  // namespace experiments::detail

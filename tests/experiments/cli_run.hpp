#pragma once
// The `cera` program run in the test's process (run_cli), its output captured.
#include <sstream>
#include <string>
#include <vector>

#include "experiments/cli.hpp"

namespace experiments::testing {

struct CliRun {
  int code = -1;
  std::string out;
  std::string err;
};

inline CliRun run_cli_captured(const std::vector<std::string>& args) {
  std::ostringstream out, err;
  CliRun r;
  r.code = run_cli(args, out, err);
  r.out = out.str();
  r.err = err.str();
  return r;
}

}  // namespace experiments::testing

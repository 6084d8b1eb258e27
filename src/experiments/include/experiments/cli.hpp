#pragma once
// The `cera` command:
//
//   cera run [SCENARIO] [--out DIR] [--seed N] [--duration S] [--model NAME]
//            [--mode lockstep|fast|realtime] [--workers N] [--trace LEVEL] [--no-video]
//            [--set PATH=VALUE]...
//   cera models
//   cera help
//
// SCENARIO is a scenario file, or the name of a built-in one (scenarios/NAME.xml); without
// it, scenarios/default.xml. Flags override the scenario, in the order given; --set reaches
// any parameter by its path. Default --out: results/<scenario name>-<model>-seed<N>/ under the
// current directory. Exit codes: 0 completed, 2 bad input, 3 any other end of the episode.
#include <atomic>
#include <filesystem>
#include <optional>
#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "experiments/scenario.hpp"

namespace experiments {

class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct ParameterOverride {
  std::string path;     // "run.seed"
  std::string value;
  std::string origin;   // the flag, for messages: "--seed"
};

struct CommandLine {
  enum class Command { run, models, help };
  Command command = Command::help;
  std::optional<std::string> scenario;             // run: a file or a built-in name
  std::optional<std::filesystem::path> out_dir;    // run: --out
  std::vector<ParameterOverride> overrides;        // run: in the order given
};

// `args` without the program name. Throws UsageError with a one-line message.
CommandLine parse_command_line(const std::vector<std::string>& args);

// The scenario file a run names: an existing file, else a built-in scenario's name, else the
// default scenario. Throws ScenarioError when neither exists.
std::filesystem::path scenario_file(const CommandLine& command);

// The scenario a run command describes: the file with the overrides applied.
Scenario scenario_for(const CommandLine& command,
                      const cera::ModelRegistry& models = cera::ModelRegistry::builtin());

// The whole program; returns the exit code. `stop` interrupts a running episode.
int run_cli(const std::vector<std::string>& args, std::ostream& out, std::ostream& err,
            const std::atomic<bool>* stop = nullptr);

}  // namespace experiments

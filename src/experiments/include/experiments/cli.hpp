#pragma once
// The `cera` command:
//
//   cera run [SCENARIO] [--out DIR] [--seed N] [--duration S] [--model NAME]
//            [--mode lockstep|fast|realtime] [--workers N] [--trace LEVEL] [--no-video]
//            [--no-report] [--set PATH=VALUE]...
//   cera sweep SWEEP.xml [--out DIR] [-j N] [--shard K/N] [--resume]
//   cera sweep --merge DIR
//   cera compare [SCENARIO] [--models A,B,...] [--seeds LIST] [--out DIR] [-j N]
//                [--duration S] [--mode M] [--workers N] [--trace LEVEL] [--no-video]
//                [--set PATH=VALUE]...
//   cera trace DIR --at T | --why ID | --type TYPE [--from T0] [--to T1]
//   cera export DIR --mcap OUT.mcap
//   cera report DIR
//   cera models
//   cera help
//
// SCENARIO is a scenario file, or the name of a built-in one (scenarios/NAME.xml); without
// it, scenarios/default.xml. Flags override the scenario, in the order given; --set reaches
// any parameter by its path. Default --out: results/<scenario name>-<model>-seed<N>/ under the
// current directory. Exit codes: 0 completed, 2 bad input, 3 any other end of the episode.
//
// sweep runs a sweep file's episodes, each in its own `cera run` process, N at a time, into DIR
// (default results/sweep-<name>/) and writes summary.csv, aggregate.csv and plots there; with
// --shard only the K-th of N fixed parts (no summary: --merge DIR builds it from every shard's
// folders). compare is a sweep over model.name (default models null,curiosity,frontier, seeds
// 1-10, DIR results/compare-<scenario name>/) that also prints its Markdown table. Exit codes
// (also of --merge): 0 every episode complete, 2 bad input, 3 otherwise (a failed, interrupted
// or missing episode).
//
// Test hook: with CERA_TEST_CRASH_SEED=N in the environment, `cera run` of seed N kills itself
// with SIGSEGV before its episode starts (the sweep tests' crashing model).
#include <atomic>
#include <cstdint>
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
  enum class Command { run, models, help, sweep, compare };
  Command command = Command::help;
  std::optional<std::string> scenario;             // run, compare: a file or a built-in name
  std::optional<std::filesystem::path> out_dir;    // run, sweep, compare: --out
  std::vector<ParameterOverride> overrides;        // run, compare: in the order given
  bool report = true;                              // run: write report.html (--no-report)

  std::optional<std::filesystem::path> sweep_file; // sweep
  std::optional<std::filesystem::path> merge_dir;  // sweep --merge
  int jobs = 1;                                    // sweep, compare: -j
  std::size_t shard_index = 1;                     // sweep: --shard K/N
  std::size_t shard_count = 1;
  bool resume = false;                             // sweep: --resume
  std::vector<std::string> models;                 // compare: --models (empty: the default)
  std::vector<std::uint64_t> seeds;                // compare: --seeds (empty: the default)
};

// `args` without the program name. Throws UsageError with a one-line message.
CommandLine parse_command_line(const std::vector<std::string>& args);

// The scenario file a run names: an existing file, else a built-in scenario's name, else the
// default scenario. Throws ScenarioError when neither exists.
std::filesystem::path scenario_file(const CommandLine& command);

// The scenario a run command describes: the file with the overrides applied.
Scenario scenario_for(const CommandLine& command,
                      const cera::ModelRegistry& models = cera::ModelRegistry::builtin());

// The whole program; returns the exit code. `stop` interrupts a running episode (or sweep);
// `hurry`, set after it, shortens the episode's clean-up (EpisodeOptions::hurry).
int run_cli(const std::vector<std::string>& args, std::ostream& out, std::ostream& err,
            const std::atomic<bool>* stop = nullptr, const std::atomic<bool>* hurry = nullptr);

}  // namespace experiments

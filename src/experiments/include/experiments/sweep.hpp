#pragma once
// Sweeps (ablation studies): a base scenario, a list of seeds and parameters to vary, taken as a
// grid. Every episode runs in its own `cera run` process, N at a time, into its own folder of
// the sweep folder; the sweep folder then gets summary.csv (one row per episode), aggregate.csv
// (per condition: mean, sd and 95% confidence interval of each metric) and plots. The schema of
// sweep files is the comment at the top of scenarios/sweeps/sonar_noise.xml.
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <ostream>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "experiments/cli.hpp"

namespace experiments {

// Larger sweeps are refused: they are almost always a mistake in a values list.
inline constexpr std::size_t kMaxSweepEpisodes = 100000;

struct SweepParameter {
  std::string path;                     // a scenario parameter path: "noise.sonar.range_sd_m"
  std::vector<std::string> values;      // as written, in order
  std::string origin;                   // "FILE:LINE" of its <vary>
};

struct Sweep {
  std::string name = "sweep";
  std::filesystem::path scenario;       // the base scenario file, absolute
  std::vector<std::uint64_t> seeds;     // in the order given
  std::vector<ParameterOverride> fixed; // <set>: applied to every episode, before the varied ones
  std::vector<SweepParameter> varied;   // the grid: the first is the outermost loop
  std::string source;                   // the sweep file, for messages
};

// Reads a sweep file (relative paths resolve against its folder). Checks the syntax, the seeds,
// that the base scenario loads and that every fixed and varied value is valid for it (each on
// its own: set on the base scenario), and the grid's size. Throws ScenarioError "FILE:LINE: ...".
Sweep load_sweep(const std::filesystem::path& file);
// The same from text. `check_scenario` false skips loading the base scenario (merging a sweep
// folder on a machine that does not have it).
Sweep parse_sweep(std::string_view xml, const std::string& source, const std::filesystem::path& base_dir,
                  bool check_scenario = true);
// The sweep as a file (paths absolute): the sweep folder's sweep.xml, read back by --merge.
std::string to_xml(const Sweep& sweep);

// "1-10", "1, 3, 5-7": ranges inclusive, in the order given, no duplicates. Throws
// std::invalid_argument saying what was expected.
std::vector<std::uint64_t> parse_seed_list(std::string_view text);

// One episode of the grid.
struct SweepEpisode {
  std::size_t index = 0;                // position in the grid
  std::size_t condition = 0;            // index of its combination of varied values
  std::vector<std::string> values;      // one per varied parameter
  std::uint64_t seed = 0;
  std::string folder;                   // "03_noise.sonar.range_sd_m=0.05_model.name=null_seed2"
};

// Every episode, conditions in grid order (first varied parameter outermost), seeds innermost.
// Folder names are deterministic and unique.
std::vector<SweepEpisode> expand_grid(const Sweep& sweep);
std::size_t episode_count(const Sweep& sweep);   // conditions x seeds, without overflow (saturates)

// The arguments of the `cera run` that runs `episode` (without the program name).
std::vector<std::string> run_arguments(const Sweep& sweep, const SweepEpisode& episode,
                                       const std::filesystem::path& episode_dir);

// A fixed K-th of the episodes (K in 1..N): those with index % N == K - 1.
struct Shard {
  std::size_t index = 1;
  std::size_t count = 1;
  bool contains(const SweepEpisode& episode) const { return episode.index % count == index - 1; }
};
Shard parse_shard(std::string_view text);       // "K/N"; throws std::invalid_argument

struct SweepOptions {
  std::filesystem::path out_dir;                // the sweep folder
  int jobs = 1;                                 // episodes at a time
  Shard shard;
  bool resume = false;                          // skip episodes with a complete result
  std::filesystem::path program = "/proc/self/exe";  // the cera binary the episodes run in
  const std::atomic<bool>* stop = nullptr;      // when true: the episodes are stopped, reaped
  const std::atomic<bool>* hurry = nullptr;     // when true too: each gets a second stop (hurry)
  std::ostream* progress = nullptr;             // progress lines (or a bar, if `tty`)
  bool tty = false;
};

struct SweepOutcome {
  std::size_t episodes = 0;                     // in this shard
  std::size_t skipped = 0;                      // complete already (--resume)
  std::size_t completed = 0;                    // ran this time, with a complete result
  std::size_t failed = 0;                       // ran this time: crashed, bad input, other status
  std::size_t interrupted = 0;                  // stopped by the sweep, or never started
  bool stopped = false;
};

// Runs the shard's episodes into options.out_dir/<folder>/ and writes out_dir/sweep.xml and
// out_dir/inputs.json (the content hashes of the files the episodes read). Throws ScenarioError
// if out_dir holds files but no sweep, a different sweep, or the same sweep whose base scenario,
// worlds or maps have changed since it started; OutputError if the folder cannot be written.
SweepOutcome run_sweep(const Sweep& sweep, const SweepOptions& options);

// A complete result: metrics.json with status completed or failed_expectations.
bool has_complete_result(const std::filesystem::path& episode_dir);

// Builds summary.csv, aggregate.csv and the plots of a sweep folder from its sweep.xml and its
// episodes' folders (those of every shard). Episodes without metrics.json get the status the
// sweep recorded for them (interrupted: stopped, or not started by a stopped sweep; crashed;
// failed) or, without that either, `missing`. Returns the sweep it read.
Sweep merge_sweep(const std::filesystem::path& dir);

// Statistics of one metric over a condition's episodes (aggregate.csv).
struct MetricStatistics {
  std::size_t n = 0;
  double mean = 0.0;
  std::optional<double> sd;                     // sample standard deviation (n - 1); n >= 2
  std::optional<double> ci_low;                 // 95% confidence interval of the mean, Student's t
  std::optional<double> ci_high;
};
MetricStatistics describe(std::span<const double> values);   // n == 0: mean 0, nothing else
// The p-quantile of Student's t distribution with `df` degrees of freedom (p in (0, 1), df > 0).
double student_t_quantile(double p, double df);

}  // namespace experiments

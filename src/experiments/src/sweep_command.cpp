#include "sweep_command.hpp"

#include <unistd.h>

#include <algorithm>
#include <iostream>

#include "experiments/compare.hpp"
#include "experiments/output_files.hpp"
#include "experiments/sweep.hpp"
#include "sweep_summary.hpp"

namespace experiments::detail {

namespace {

constexpr int kBadInput = 2;
constexpr int kIncomplete = 3;

const char* const kDefaultModels[] = {"null", "curiosity", "frontier"};

// Counts of a sweep folder's episodes by how they ended, for the closing line.
std::string tally(const SweepResults& r) {
  std::size_t complete = 0, missing = 0;
  for (const EpisodeRecord& record : r.records) {
    complete += is_complete_status(record.status);
    missing += record.status == "missing";
  }
  const std::size_t failed = r.records.size() - complete - missing;
  return std::to_string(r.records.size()) + " episodes: " + std::to_string(complete) + " complete, " +
         std::to_string(failed) + " failed or interrupted, " + std::to_string(missing) + " missing";
}

// Runs `sweep` into `dir` as the command line says, then (unsharded) writes its summary.
// Returns the exit code and whether the summary was written.
int execute(const Sweep& sweep, const std::filesystem::path& dir, const CommandLine& c, std::ostream& out,
            std::ostream& err, const std::atomic<bool>* stop, const std::atomic<bool>* hurry) {
  SweepOptions options;
  options.out_dir = dir;
  options.jobs = c.jobs;
  options.shard = {c.shard_index, c.shard_count};
  options.resume = c.resume;
  options.stop = stop;
  options.hurry = hurry;
  options.progress = &err;
  options.tty = &err == &std::cerr && isatty(STDERR_FILENO);
  const SweepOutcome r = run_sweep(sweep, options);

  out << sweep.name;
  if (c.shard_count > 1) out << " shard " << c.shard_index << "/" << c.shard_count;
  out << ": " << r.episodes << " episodes: " << r.completed << " completed, " << r.skipped << " complete already, "
      << r.failed << " failed, " << r.interrupted << " interrupted -> " << dir.string() << "\n";
  if (c.shard_count > 1) {
    out << "when every shard is done: cera sweep --merge " << dir.string() << "\n";
  } else {
    merge_sweep(dir);
    out << "summary.csv, aggregate.csv and plots in " << dir.string() << "\n";
  }
  if (r.stopped) err << "cera: sweep stopped; rerun it with --resume to finish it\n";
  return r.failed || r.interrupted ? kIncomplete : 0;
}

// Bad input is exit code 2 with its one line; anything else that escapes is 3.
template <class F>
int guarded(std::ostream& err, F&& f) {
  try {
    return f();
  } catch (const ScenarioError& e) {
    err << e.what() << "\n";
    return kBadInput;
  } catch (const std::exception& e) {
    err << "cera: " << e.what() << "\n";
    return kIncomplete;
  }
}

}  // namespace

int run_sweep_command(const CommandLine& c, std::ostream& out, std::ostream& err, const std::atomic<bool>* stop,
                      const std::atomic<bool>* hurry) {
  return guarded(err, [&] {
    if (c.merge_dir) {
      const SweepResults results = read_results(*c.merge_dir);
      write_results(results, *c.merge_dir);
      out << results.sweep.name << ": merged " << tally(results) << " -> " << c.merge_dir->string() << "\n";
      // as `cera sweep` exits: a pipeline must not take a merge of missing episodes for done
      const bool all_complete = std::all_of(results.records.begin(), results.records.end(),
                                            [](const EpisodeRecord& r) { return is_complete_status(r.status); });
      if (!all_complete) err << "cera: not every episode is complete: " << tally(results) << "\n";
      return all_complete ? 0 : kIncomplete;
    }
    const Sweep sweep = load_sweep(*c.sweep_file);
    const std::filesystem::path dir =
        c.out_dir ? *c.out_dir : std::filesystem::current_path() / "results" / ("sweep-" + sweep.name);
    return execute(sweep, dir, c, out, err, stop, hurry);
  });
}

int run_compare_command(const CommandLine& c, std::ostream& out, std::ostream& err, const std::atomic<bool>* stop,
                        const std::atomic<bool>* hurry) {
  return guarded(err, [&] {
    Comparison comparison;
    comparison.scenario = scenario_file(c);
    comparison.models = c.models.empty() ? std::vector<std::string>(std::begin(kDefaultModels), std::end(kDefaultModels))
                                         : c.models;
    comparison.seeds = c.seeds.empty() ? parse_seed_list("1-10") : c.seeds;
    comparison.overrides = c.overrides;
    const Sweep sweep = comparison_sweep(comparison);
    const std::filesystem::path dir = c.out_dir ? *c.out_dir : std::filesystem::current_path() / "results" / sweep.name;
    const int code = execute(sweep, dir, c, out, err, stop, hurry);
    const std::string table = comparison_table(dir);
    write_file_atomically(dir / "compare.md", table);
    out << "\n" << table;
    return code;
  });
}

}  // namespace experiments::detail

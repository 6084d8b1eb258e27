// A sweep folder's summary: summary.csv, aggregate.csv, paired.csv, the plots and report.html, from the
// episodes' folders (of every shard that wrote into it). The same code ends an unsharded sweep, so that a merged
// sharded run and an unsharded one give the same files.
#include "experiments/output_files.hpp"
#include "experiments/sweep.hpp"
#include "sweep_plots.hpp"
#include "sweep_report.hpp"
#include "sweep_summary.hpp"

namespace experiments {

namespace detail {

ReportFile write_results(const SweepResults& results, const std::filesystem::path& dir) {
  write_file_atomically(dir / "summary.csv", summary_csv(results));
  write_file_atomically(dir / "aggregate.csv", aggregate_csv(results));
  write_file_atomically(dir / "paired.csv", paired_csv(results));
  return write_sweep_report_file(results, dir, write_sweep_plots(results, dir));
}

}  // namespace detail

Sweep merge_sweep(const std::filesystem::path& dir) {
  const detail::SweepResults results = detail::read_results(dir);
  detail::write_results(results, dir);
  return results.sweep;
}

}  // namespace experiments

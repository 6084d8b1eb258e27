#pragma once
// A sweep folder's results: every episode's record, the statistics per condition, and their
// CSV files (summary.csv: one row per episode; aggregate.csv: one row per condition; paired.csv:
// each condition's paired differences from its reference condition).
#include <filesystem>
#include <string>
#include <vector>

#include "experiments/report.hpp"
#include "experiments/sweep.hpp"
#include "sweep_records.hpp"

namespace experiments::detail {

struct ConditionAggregate {
  std::vector<std::string> values;          // one per varied parameter
  std::size_t episodes = 0;                 // in the grid
  std::vector<const EpisodeRecord*> complete;  // the episodes the statistics count
  std::vector<MetricStatistics> metrics;    // one per metric_columns()
};

struct SweepResults {
  Sweep sweep;
  std::vector<SweepEpisode> episodes;
  std::vector<EpisodeRecord> records;       // one per episode
  std::vector<ConditionAggregate> conditions;
};

// Reads dir/sweep.xml and every episode's folder. Throws ScenarioError without sweep.xml.
SweepResults read_results(const std::filesystem::path& dir);

// summary.csv, aggregate.csv, the plots and report.html into `dir` (sweep_merge.cpp).
ReportFile write_results(const SweepResults& results, const std::filesystem::path& dir);

std::string summary_csv(const SweepResults& results);
std::string aggregate_csv(const SweepResults& results);

// A condition against its reference, episode by episode. The reference has the first value of
// the first varied parameter (the healthy sensor in a fault sweep, the first model in a
// comparison) and the same values of the others; two episodes pair when they share the seed,
// and so the start pose, the world and the noise streams. A paired difference is the honest
// test of "the fault raised coverage": seed to seed variation cancels out of it.
struct PairedComparison {
  std::size_t condition = 0;
  std::size_t reference = 0;
  std::size_t pairs = 0;                       // seeds complete in both
  std::vector<MetricStatistics> differences;   // condition minus reference; one per metric_columns()
};
std::vector<PairedComparison> paired_comparisons(const SweepResults& results);
// paired.csv: one row per condition off the reference (wall-clock metrics left out).
std::string paired_csv(const SweepResults& results);

// "noise.sonar.range_sd_m=0.02, model.name=null" for a condition (worlds by their stem);
// "all episodes" without varied parameters.
std::string condition_label(const Sweep& sweep, const std::vector<std::string>& values);

}  // namespace experiments::detail

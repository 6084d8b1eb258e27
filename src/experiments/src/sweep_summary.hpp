#pragma once
// A sweep folder's results: every episode's record, the statistics per condition, and their
// CSV files (summary.csv: one row per episode; aggregate.csv: one row per condition).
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

// "noise.sonar.range_sd_m=0.02, model.name=null" for a condition (worlds by their stem);
// "all episodes" without varied parameters.
std::string condition_label(const Sweep& sweep, const std::vector<std::string>& values);

}  // namespace experiments::detail

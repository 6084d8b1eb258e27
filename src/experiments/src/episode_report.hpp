#pragma once
// The episode runner's step that writes report.html (experiments/report.hpp) before metrics.json.
#include <filesystem>

#include "experiments/metrics.hpp"
#include "report_data.hpp"

namespace experiments::detail {

// Writes DIR/report.html showing `m` as the metrics; a failure becomes a warning in `m`. With
// `summary` (EpisodeTrace::report_summary()) the trace is not read again.
void write_report_of_episode(const std::filesystem::path& dir, EpisodeMetrics& m, EpisodeSummary* summary = nullptr);

}  // namespace experiments::detail

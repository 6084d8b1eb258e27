#pragma once
// The episode runner's step that writes report.html (experiments/report.hpp) before metrics.json.
#include <filesystem>

#include "experiments/metrics.hpp"

namespace experiments::detail {

// Writes DIR/report.html showing `m` as the metrics; a failure becomes a warning in `m`.
void write_report_of_episode(const std::filesystem::path& dir, EpisodeMetrics& m);

}  // namespace experiments::detail

#pragma once
// What a sweep folder says about each of its episodes: the episode's metrics.json if it wrote
// one, else how its process ended (exit.json, written by the sweep), else nothing (missing).
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "process.hpp"

namespace experiments::detail {

inline constexpr const char* kMetricsFile = "metrics.json";
inline constexpr const char* kExitFile = "exit.json";   // the episode process's end
inline constexpr const char* kLogFile = "cera.log";     // its stdout and stderr

struct CoveragePoint {
  double time_s = 0.0;
  double coverage = 0.0;
};

struct EpisodeRecord {
  std::string status;       // metrics.json's, else from exit.json: interrupted (SIGTERM, SIGINT),
                            // crashed (another signal), failed (an exit code); else missing
  std::string message;
  nlohmann::json metrics;   // null without metrics.json
  std::vector<CoveragePoint> coverage;   // coverage.csv; empty without it
};

// A complete result: the episode ran to an end the sweep keeps (completed, failed_expectations).
bool is_complete_status(const std::string& status);

EpisodeRecord read_record(const std::filesystem::path& episode_dir);

// exit.json, and the last line of the episode's log as the reason when it wrote no metrics.
void write_exit_record(const std::filesystem::path& episode_dir, const ProcessExit& exit);

// One number of a summary row, from metrics.json.
struct MetricColumn {
  const char* name;          // the column: "coverage_final", "reflex_latency_p50_ms"
  const char* pointer;       // its place in metrics.json: "/reflex_latency_ms/p50"
  bool wall_clock;           // depends on the machine (wall_time_s), not on the scenario
};
const std::vector<MetricColumn>& metric_columns();
// The column's value in `metrics`; nothing if it is null or absent.
std::optional<double> metric_value(const nlohmann::json& metrics, const MetricColumn& column);

}  // namespace experiments::detail

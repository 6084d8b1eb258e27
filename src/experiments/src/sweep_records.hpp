#pragma once
// What a sweep folder says about each of its episodes: the episode's metrics.json if it wrote
// one, else how the sweep saw it end (exit.json: its process's exit, or that a stopped sweep
// never started it), else nothing (missing: another shard's, or not run yet).
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "process.hpp"

namespace experiments::detail {

inline constexpr const char* kMetricsFile = "metrics.json";
inline constexpr const char* kExitFile = "exit.json";   // how the sweep saw the episode end
inline constexpr const char* kLogFile = "cera.log";     // its stdout and stderr

struct CoveragePoint {
  double time_s = 0.0;
  double coverage = 0.0;
};

// coverage.csv's rows; a torn file gives the rows before the tear, a missing one none.
std::vector<CoveragePoint> read_coverage(const std::filesystem::path& file);

struct EpisodeRecord {
  std::string status;       // metrics.json's, else exit.json's (exit_status), else missing
  std::string message;
  nlohmann::json metrics;   // null without metrics.json
  std::vector<CoveragePoint> coverage;   // coverage.csv; empty without it
};

// A complete result: the episode ran to an end the sweep keeps (completed, failed_expectations).
bool is_complete_status(const std::string& status);

EpisodeRecord read_record(const std::filesystem::path& episode_dir);

// The status of an episode whose process ended without metrics.json: interrupted if a stop
// reached it before its handler did (SIGTERM, SIGINT, SIGHUP) or, once the sweep had forwarded it a
// stop (`stopped`), if it died of the sweep's SIGKILL or exited with the code of an
// interrupted episode; else crashed (another signal), completed or failed_expectations (exit
// codes 0 and 4: read with its metrics.json; without it, failed) or failed (another exit code).
std::string exit_status(const ProcessExit& exit, bool stopped);

// exit.json: the process's exit, its exit_status and the last line of the episode's log (the
// reason, when it wrote no metrics).
void write_exit_record(const std::filesystem::path& episode_dir, const ProcessExit& exit, bool stopped);
// exit.json of an episode that a stopped sweep never started: interrupted.
void write_not_started_record(const std::filesystem::path& episode_dir);

// One number of a summary row, from metrics.json.
struct MetricColumn {
  const char* name;          // the column: "coverage_final", "reflex_latency_p50_ms"
  const char* pointer;       // its place in metrics.json: "/reflex_latency_ms/p50"
  bool wall_clock;           // depends on the machine (wall_time_s), not on the scenario
};
const std::vector<MetricColumn>& metric_columns();
// The column's value in `metrics`; nothing if it is null or absent.
std::optional<double> column_value(const nlohmann::json& metrics, const MetricColumn& column);

}  // namespace experiments::detail

#include "sweep_records.hpp"

#include <csignal>
#include <fstream>
#include <sstream>

#include "experiments/episode.hpp"
#include "experiments/output_files.hpp"

namespace experiments::detail {

namespace {

std::optional<std::string> read_text(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string last_line(const std::string& text) {
  std::size_t end = text.find_last_not_of("\r\n");
  if (end == std::string::npos) return "";
  const std::size_t begin = text.rfind('\n', end);
  return text.substr(begin == std::string::npos ? 0 : begin + 1, end - (begin == std::string::npos ? 0 : begin + 1) + 1);
}

}  // namespace

std::vector<CoveragePoint> read_coverage(const std::filesystem::path& file) {
  std::vector<CoveragePoint> points;
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);  // the header
  while (std::getline(in, line)) {
    const std::size_t comma = line.find(',');
    if (comma == std::string::npos) break;
    try {
      points.push_back({std::stod(line.substr(0, comma)), std::stod(line.substr(comma + 1))});
    } catch (const std::exception&) {
      break;  // a torn file: keep what reads
    }
  }
  return points;
}

bool is_complete_status(const std::string& status) { return status == "completed" || status == "failed_expectations"; }

EpisodeRecord read_record(const std::filesystem::path& episode_dir) {
  EpisodeRecord r;
  if (const std::optional<std::string> text = read_text(episode_dir / kMetricsFile)) {
    r.metrics = nlohmann::json::parse(*text, nullptr, false);
    if (!r.metrics.is_discarded() && r.metrics.is_object()) {
      r.status = r.metrics.value("status", "failed");
      r.message = r.metrics.value("message", "");
      r.coverage = read_coverage(episode_dir / "coverage.csv");
      return r;
    }
    r.metrics = nullptr;
  }
  if (const std::optional<std::string> text = read_text(episode_dir / kExitFile)) {
    const nlohmann::json exit = nlohmann::json::parse(*text, nullptr, false);
    if (!exit.is_discarded() && exit.is_object()) {
      // a record without a status (written by hand) is read as a process the sweep did not stop
      r.status = exit.contains("status") ? exit.value("status", "failed")
                                         : exit_status({exit.value("exit_code", 0), exit.value("signal", 0)}, false);
      r.message = exit.value("description", "");
      const std::string reason = exit.value("reason", "");
      if (!reason.empty()) r.message += ": " + reason;
      if (is_complete_status(r.status)) {  // a complete result is its metrics.json, which is not there
        r.status = "failed";
        r.message += " (but no metrics.json)";
      }
      return r;
    }
  }
  r.status = "missing";
  r.message = "no result in " + episode_dir.filename().string();
  return r;
}

std::string exit_status(const ProcessExit& exit, bool stopped) {
  // a stop that reached the episode before its handler was installed is still a stop
  if (exit.signal == SIGTERM || exit.signal == SIGINT || exit.signal == SIGHUP) return "interrupted";
  if (stopped && (exit.signal == SIGKILL || (exit.signal == 0 && exit.exit_code == exit_code(EpisodeStatus::interrupted)))) {
    return "interrupted";
  }
  if (exit.signal > 0) return "crashed";
  // the exit codes of `cera run` that mean a complete result (its metrics.json says which)
  if (exit.exit_code == exit_code(EpisodeStatus::completed)) return "completed";
  if (exit.exit_code == exit_code(EpisodeStatus::failed_expectations)) return "failed_expectations";
  return "failed";
}

void write_exit_record(const std::filesystem::path& episode_dir, const ProcessExit& exit, bool stopped) {
  nlohmann::json j;
  j["status"] = exit_status(exit, stopped);
  j["exit_code"] = exit.exit_code;
  j["signal"] = exit.signal;
  j["description"] = exit.describe();
  j["reason"] = last_line(read_text(episode_dir / kLogFile).value_or(""));
  write_file_atomically(episode_dir / kExitFile, j.dump(2) + "\n");
}

void write_not_started_record(const std::filesystem::path& episode_dir) {
  nlohmann::json j;
  j["status"] = "interrupted";
  j["description"] = "not started: the sweep was stopped";
  write_file_atomically(episode_dir / kExitFile, j.dump(2) + "\n");
}

const std::vector<MetricColumn>& metric_columns() {
  static const std::vector<MetricColumn> columns = {
      {"coverage_final", "/coverage_final", false},
      {"map_accuracy", "/map_accuracy", false},
      {"map_false_free_m2", "/map_false_free_m2", false},
      {"map_false_occupied_m2", "/map_false_occupied_m2", false},
      {"odometry_error_final_m", "/odometry_error_m/final", false},
      {"odometry_error_max_m", "/odometry_error_m/max", false},
      {"time_to_coverage_0.5_s", "/time_to_coverage_s/0.5", false},
      {"time_to_coverage_0.8_s", "/time_to_coverage_s/0.8", false},
      {"reachable_area_m2", "/reachable_area_m2", false},
      {"path_length_m", "/path_length_m", false},
      {"bumper_events", "/bumper_events", false},
      {"bump_max_duration_s", "/bump_max_duration_s", false},
      {"reflex_latency_p50_ms", "/reflex_latency_ms/p50", false},
      {"reflex_latency_p99_ms", "/reflex_latency_ms/p99", false},
      {"reflex_latency_max_ms", "/reflex_latency_ms/max", false},
      {"reflex_latency_count", "/reflex_latency_ms/count", false},
      {"avoidance_latency_p50_ms", "/avoidance_latency_ms/p50", false},
      {"avoidance_latency_p99_ms", "/avoidance_latency_ms/p99", false},
      {"avoidance_latency_max_ms", "/avoidance_latency_ms/max", false},
      {"avoidance_latency_count", "/avoidance_latency_ms/count", false},
      {"sim_time_s", "/sim_time_s", false},
      {"cycles", "/cycles", false},
      {"cycles_due", "/cycles_due", false},
      {"wall_time_s", "/wall_time_s", true},
  };
  return columns;
}

std::optional<double> column_value(const nlohmann::json& metrics, const MetricColumn& column) {
  if (!metrics.is_object()) return std::nullopt;
  const nlohmann::json::json_pointer pointer(column.pointer);
  if (!metrics.contains(pointer)) return std::nullopt;
  const nlohmann::json& v = metrics.at(pointer);
  if (!v.is_number()) return std::nullopt;
  return v.get<double>();
}

}  // namespace experiments::detail

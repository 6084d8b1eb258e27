#include <algorithm>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "experiments/metrics.hpp"
#include "scenario_values.hpp"

namespace experiments {

namespace {

using Json = nlohmann::ordered_json;

Json optional_number(const std::optional<double>& v) { return v ? Json(*v) : Json(nullptr); }

Json latency_json(const LatencySummary& l) {
  return Json{{"p50", optional_number(l.p50_ms)},
              {"p99", optional_number(l.p99_ms)},
              {"max", optional_number(l.max_ms)},
              {"count", l.count}};
}

Json workspace_json(const cranium::WorkspaceStats& s) {
  return Json{{"posted", s.posted},
              {"invocations", s.invocations},
              {"delivered", s.delivered},
              {"below_threshold", s.below_threshold},
              {"evicted", s.evicted},
              {"expired", s.expired},
              {"wins", s.wins},
              {"forwarded", s.forwarded},
              {"context_commands", s.context_commands},
              {"parameter_commands", s.parameter_commands},
              {"processor_errors", s.processor_errors},
              {"live_items", s.live_items}};
}

Json counts_json(const cera::AgentCounts& c) {
  return Json{{"physical", workspace_json(c.physical)},
              {"mission", workspace_json(c.mission)},
              {"core_cycles", c.core_cycles},
              {"context_commands", c.context_commands},
              {"parameter_commands", c.parameter_commands},
              {"motor_commands", c.motor_commands},
              {"evasive_behaviors", c.evasive_behaviors},
              {"mismatch_percepts", c.mismatch_percepts},
              {"novelty_percepts", c.novelty_percepts},
              {"stale_actions", c.stale_actions}};
}

Json expectations_json(const std::vector<ExpectationOutcome>& outcomes) {
  Json list = Json::array();
  for (const ExpectationOutcome& x : outcomes) {
    list.push_back(Json{{"expectation", x.expectation},
                        {"at", x.origin},
                        {"passed", x.passed},
                        {"measured", optional_number(x.measured)},
                        {"bound", x.bound},
                        {"margin", optional_number(x.margin)},
                        {"note", x.note}});
  }
  return list;
}

// The key of `object` that `path` starts with (keys may hold dots: "0.5"), longest first.
const Json* step_into(const Json& object, std::string_view& path) {
  const Json* best = nullptr;
  std::size_t best_length = 0;
  for (const auto& [key, value] : object.items()) {
    const bool whole = path == key;
    const bool prefix = path.size() > key.size() && path.starts_with(key) && path[key.size()] == '.';
    if ((whole || prefix) && key.size() >= best_length) {
      best = &value;
      best_length = key.size();
    }
  }
  if (best) path.remove_prefix(std::min(path.size(), best_length + 1));
  return best;
}

void collect_paths(const Json& j, const std::string& prefix, std::vector<std::string>& out) {
  for (const auto& [key, value] : j.items()) {
    const std::string path = prefix.empty() ? key : prefix + "." + key;
    if (value.is_object()) {
      collect_paths(value, path, out);
    } else if (value.is_number() && path != "wall_time_s") {
      out.push_back(path);
    }
  }
}

}  // namespace

std::optional<std::string> cycle_shortfall(std::uint64_t cycles, std::uint64_t cycles_due) {
  if (cycles_due == 0 || static_cast<double>(cycles) >= 0.9 * static_cast<double>(cycles_due)) return std::nullopt;
  return "CERA ran " + std::to_string(cycles) + " of the " + std::to_string(cycles_due) + " cycles due (" +
         std::to_string(static_cast<int>(100.0 * static_cast<double>(cycles) / static_cast<double>(cycles_due))) +
         "%): the machine could not keep up (fewer workers, --mode lockstep, or a lower realtime_factor)";
}

std::optional<double> metric_value(std::string_view metrics_json, std::string_view path) {
  const Json j = Json::parse(metrics_json);
  const Json* at = &j;
  std::string_view rest = path;
  while (at && !rest.empty()) at = at->is_object() ? step_into(*at, rest) : nullptr;
  if (!at || !(at->is_number() || at->is_null()) || path.empty()) {
    throw std::invalid_argument("metrics.json has no number at '" + std::string(path) + "'");
  }
  if (at->is_null()) return std::nullopt;
  return at->get<double>();
}

std::vector<std::string> metric_paths() {
  // every optional field filled, so that each number shows
  EpisodeMetrics sample;
  for (double fraction : kCoverageMilestones) sample.time_to_coverage_s.emplace_back(fraction, 0.0);
  sample.reflex_latency = {1, 0.0, 0.0, 0.0};
  sample.avoidance_latency = {1, 0.0, 0.0, 0.0};
  sample.map.accuracy = 1.0;
  sample.counts = cera::AgentCounts{};
  std::vector<std::string> out;
  collect_paths(Json::parse(to_json(sample)), "", out);
  return out;
}

std::string to_json(const EpisodeMetrics& m) {
  Json j;
  j["status"] = m.status;
  j["message"] = m.message;
  j["scenario"] = m.scenario;
  j["seed"] = m.seed;
  j["model"] = m.model;
  j["world"] = m.world;
  j["mode"] = m.mode;
  j["workers"] = m.workers;
  j["sim_time_s"] = m.sim_time_s;
  j["wall_time_s"] = m.wall_time_s;
  j["steps"] = m.steps;
  j["cycles"] = m.cycles;
  j["cycles_due"] = m.cycles_due;
  j["reachable_area_m2"] = m.reachable_area_m2;
  j["coverage_final"] = m.coverage_final;
  j["map_false_free_m2"] = m.map.false_free_m2;
  j["map_false_occupied_m2"] = m.map.false_occupied_m2;
  j["map_accuracy"] = optional_number(m.map.accuracy);
  j["odometry_error_m"] = Json{{"final", m.odometry_error_final_m}, {"max", m.odometry_error_max_m}};
  Json ttc = Json::object();
  for (const auto& [fraction, time] : m.time_to_coverage_s) ttc[detail::format_number(fraction)] = optional_number(time);
  j["time_to_coverage_s"] = ttc;
  j["path_length_m"] = m.path_length_m;
  j["bumper_events"] = m.bumper_events;
  j["bump_max_duration_s"] = m.bump_max_duration_s;
  j["reflex_latency_ms"] = latency_json(m.reflex_latency);
  j["avoidance_latency_ms"] = latency_json(m.avoidance_latency);
  j["counts"] = m.counts ? counts_json(*m.counts) : Json(nullptr);
  j["video"] = Json{{"enabled", m.video.enabled},
                    {"written", m.video.written},
                    {"frames", m.video.frames},
                    {"dropped", m.video.dropped}};
  j["video_error"] = m.video.error ? Json(*m.video.error) : Json(nullptr);
  j["warnings"] = m.warnings;
  j["expectations"] = expectations_json(m.expectations);
  return j.dump(2) + "\n";
}

}  // namespace experiments

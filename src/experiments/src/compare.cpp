#include "experiments/compare.hpp"

#include <cmath>
#include <cstdio>

#include "sweep_summary.hpp"

namespace experiments {

namespace {

// The metrics of the table: coverage and how fast it came, path, bumps, reflexes.
constexpr const char* kTableMetrics[] = {"coverage_final",    "time_to_coverage_0.5_s", "time_to_coverage_0.8_s",
                                         "map_accuracy",      "map_false_free_m2",      "path_length_m",
                                         "bumper_events",     "reflex_latency_p50_ms"};

std::string significant(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3g", v);
  return buffer;
}

// "mean [low, high]"; "(n=K)" when only K of the complete episodes have the metric (a coverage
// never reached has no time).
std::string cell(const MetricStatistics& s, std::size_t complete) {
  if (s.n == 0) return "n/a";
  std::string text = significant(s.mean);
  if (s.ci_low) text += " [" + significant(*s.ci_low) + ", " + significant(*s.ci_high) + "]";
  if (s.n < complete) text += " (n=" + std::to_string(s.n) + ")";
  return text;
}

}  // namespace

Sweep comparison_sweep(const Comparison& c) {
  if (c.models.empty()) throw ScenarioError("--models: expected at least one model");
  if (c.seeds.empty()) throw ScenarioError("--seeds: expected at least one seed");
  Sweep sweep;
  sweep.scenario = std::filesystem::absolute(c.scenario).lexically_normal();
  sweep.source = "cera compare";
  sweep.seeds = c.seeds;
  sweep.fixed = c.overrides;
  sweep.varied.push_back({"model.name", c.models, "--models"});
  // the same checks as a sweep file's: the scenario, every override, every model
  Scenario base = load_scenario(sweep.scenario);
  for (const ParameterOverride& o : c.overrides) set_parameter(base, o.path, o.value, o.origin);
  sweep.name = "compare-" + base.name;
  for (std::size_t i = 0; i < c.models.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (c.models[i] == c.models[j]) throw ScenarioError("--models: the model '" + c.models[i] + "' is listed twice");
    }
    Scenario s = base;
    set_parameter(s, "model.name", c.models[i], "--models");
  }
  if (episode_count(sweep) > kMaxSweepEpisodes) {
    throw ScenarioError("cera compare: more than " + std::to_string(kMaxSweepEpisodes) + " episodes");
  }
  return sweep;
}

std::string comparison_table(const std::filesystem::path& sweep_dir) {
  const detail::SweepResults r = detail::read_results(sweep_dir);
  std::vector<std::size_t> columns;
  for (const char* name : kTableMetrics) {
    for (std::size_t i = 0; i < detail::metric_columns().size(); ++i) {
      if (std::string_view(detail::metric_columns()[i].name) == name) columns.push_back(i);
    }
  }
  std::string condition_header;
  for (const SweepParameter& p : r.sweep.varied) condition_header += (condition_header.empty() ? "" : ", ") + p.path;
  if (condition_header.empty()) condition_header = "condition";

  std::string md = "| " + condition_header + " | episodes |";
  std::string rule = "|---|---|";
  for (std::size_t i : columns) {
    md += " " + std::string(detail::metric_columns()[i].name) + " |";
    rule += "---|";
  }
  md += "\n" + rule + "\n";
  for (const detail::ConditionAggregate& c : r.conditions) {
    std::string values;
    for (const std::string& v : c.values) values += (values.empty() ? "" : ", ") + v;
    md += "| " + (values.empty() ? "all" : values) + " | " + std::to_string(c.complete.size()) + "/" +
          std::to_string(c.episodes) + " |";
    for (std::size_t i : columns) md += " " + cell(c.metrics[i], c.complete.size()) + " |";
    md += "\n";
  }
  // each model against the first, seed by seed (paired.csv): the seeds' spread cancels out
  const std::vector<detail::PairedComparison> paired = detail::paired_comparisons(r);
  if (paired.empty()) return md;
  md += "\nDifference from " + r.conditions[paired.front().reference].values[0] +
        ", seed by seed (same start pose and noise): mean [95% CI]\n\n| " + condition_header + " | pairs |";
  for (std::size_t i : columns) md += " " + std::string(detail::metric_columns()[i].name) + " |";
  md += "\n" + rule + "\n";
  for (const detail::PairedComparison& p : paired) {
    std::string values;
    for (const std::string& v : r.conditions[p.condition].values) values += (values.empty() ? "" : ", ") + v;
    md += "| " + values + " | " + std::to_string(p.pairs) + " |";
    for (std::size_t i : columns) md += " " + cell(p.differences[i], p.pairs) + " |";
    md += "\n";
  }
  return md;
}

}  // namespace experiments

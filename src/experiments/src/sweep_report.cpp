#include "sweep_report.hpp"

#include "experiments/output_files.hpp"
#include "report_assets.hpp"
#include "report_page.hpp"

namespace experiments {

namespace detail {

namespace {

using nlohmann::json;

json optional_number(const std::optional<double>& v) { return v ? json(*v) : json(); }

// [n, mean, sd, ci_low, ci_high], as aggregate.csv and paired.csv have them
json statistics_array(const std::vector<MetricStatistics>& metrics) {
  json array = json::array();
  for (const MetricStatistics& s : metrics) {
    array.push_back({s.n, s.n ? json(s.mean) : json(), optional_number(s.sd), optional_number(s.ci_low), optional_number(s.ci_high)});
  }
  return array;
}

}  // namespace

json sweep_report_data(const SweepResults& r, const std::filesystem::path& dir, const std::vector<std::filesystem::path>& plots) {
  json data;
  data["format"] = "cera-sweep-report";
  data["version"] = 1;
  data["name"] = r.sweep.name;
  data["source"] = r.sweep.source;
  data["scenario"] = r.sweep.scenario.string();
  data["seeds"] = r.sweep.seeds;
  data["varied"] = json::array();
  for (const SweepParameter& p : r.sweep.varied) data["varied"].push_back(p.path);
  data["fixed"] = json::array();
  for (const ParameterOverride& o : r.sweep.fixed) data["fixed"].push_back({o.path, o.value});
  data["columns"] = json::array();
  for (const MetricColumn& c : metric_columns()) data["columns"].push_back({{"name", c.name}, {"wall_clock", c.wall_clock}});
  data["episodes"] = json::array();
  for (std::size_t i = 0; i < r.episodes.size(); ++i) {
    const SweepEpisode& e = r.episodes[i];
    const EpisodeRecord& record = r.records[i];
    json metrics = json::array();
    for (const MetricColumn& c : metric_columns()) metrics.push_back(optional_number(column_value(record.metrics, c)));
    data["episodes"].push_back({{"folder", e.folder},
                                {"values", e.values},
                                {"seed", e.seed},
                                {"status", record.status},
                                {"message", record.message},
                                {"metrics", std::move(metrics)},
                                {"report", std::filesystem::exists(dir / e.folder / "report.html")}});
  }
  data["conditions"] = json::array();
  for (const ConditionAggregate& c : r.conditions) {
    data["conditions"].push_back({{"label", condition_label(r.sweep, c.values)},
                                  {"values", c.values},
                                  {"episodes", c.episodes},
                                  {"complete", c.complete.size()},
                                  {"metrics", statistics_array(c.metrics)}});
  }
  data["paired"] = json::array();
  for (const PairedComparison& p : paired_comparisons(r)) {
    data["paired"].push_back({{"values", r.conditions[p.condition].values},
                              {"reference", r.conditions[p.reference].values},
                              {"pairs", p.pairs},
                              {"metrics", statistics_array(p.differences)}});
  }
  data["plots"] = json::array();
  for (const std::filesystem::path& p : plots) data["plots"].push_back(p.filename().string());
  return data;
}

ReportFile write_sweep_report_file(const SweepResults& r, const std::filesystem::path& dir,
                                   const std::vector<std::filesystem::path>& plots) {
  const std::string json = script_json(sweep_report_data(r, dir, plots));
  const std::string page = report_page(kSweepPageHtml, kSweepPageScript, json, r.sweep.name);
  ReportFile file{dir / "report.html", page.size(), json.size()};
  write_file_atomically(file.path, page);
  return file;
}

}  // namespace detail

ReportFile write_sweep_report(const std::filesystem::path& dir) {
  const detail::SweepResults results = detail::read_results(dir);
  return detail::write_results(results, dir);
}

}  // namespace experiments

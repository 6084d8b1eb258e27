#include "sweep_summary.hpp"

#include <fstream>
#include <sstream>

#include "scenario_values.hpp"

namespace experiments::detail {

namespace {

std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

std::string number_field(const std::optional<double>& v) { return v ? format_number(*v) : ""; }

void add_row(std::string& csv, const std::vector<std::string>& fields) {
  for (std::size_t i = 0; i < fields.size(); ++i) csv += (i ? "," : "") + csv_field(fields[i]);
  csv += "\n";
}

}  // namespace

SweepResults read_results(const std::filesystem::path& dir) {
  const std::filesystem::path file = dir / "sweep.xml";
  std::ifstream in(file, std::ios::binary);
  if (!in) throw ScenarioError(file.string() + ": no sweep here (expected the sweep.xml that `cera sweep` writes)");
  std::ostringstream text;
  text << in.rdbuf();

  SweepResults r;
  r.sweep = parse_sweep(text.str(), file.string(), dir, /*check_scenario=*/false);
  r.episodes = expand_grid(r.sweep);
  r.records.reserve(r.episodes.size());
  for (const SweepEpisode& e : r.episodes) r.records.push_back(read_record(dir / e.folder));

  for (std::size_t i = 0; i < r.episodes.size(); ++i) {
    const SweepEpisode& e = r.episodes[i];
    if (e.condition >= r.conditions.size()) r.conditions.push_back({e.values, 0, {}, {}});
    ConditionAggregate& c = r.conditions[e.condition];
    ++c.episodes;
    if (is_complete_status(r.records[i].status)) c.complete.push_back(&r.records[i]);
  }
  for (ConditionAggregate& c : r.conditions) {
    for (const MetricColumn& column : metric_columns()) {
      std::vector<double> values;
      for (const EpisodeRecord* record : c.complete) {
        if (const std::optional<double> v = column_value(record->metrics, column)) values.push_back(*v);
      }
      c.metrics.push_back(describe(values));
    }
  }
  return r;
}

std::string summary_csv(const SweepResults& r) {
  std::vector<std::string> header{"episode"};
  for (const SweepParameter& p : r.sweep.varied) header.push_back(p.path);
  for (const char* name : {"seed", "status", "message"}) header.emplace_back(name);
  for (const MetricColumn& column : metric_columns()) header.emplace_back(column.name);
  std::string csv;
  add_row(csv, header);
  for (std::size_t i = 0; i < r.episodes.size(); ++i) {
    const SweepEpisode& e = r.episodes[i];
    std::vector<std::string> row{e.folder};
    row.insert(row.end(), e.values.begin(), e.values.end());
    row.push_back(std::to_string(e.seed));
    row.push_back(r.records[i].status);
    row.push_back(r.records[i].message);
    for (const MetricColumn& column : metric_columns()) row.push_back(number_field(column_value(r.records[i].metrics, column)));
    add_row(csv, row);
  }
  return csv;
}

std::string aggregate_csv(const SweepResults& r) {
  std::vector<std::string> header;
  for (const SweepParameter& p : r.sweep.varied) header.push_back(p.path);
  header.emplace_back("episodes");
  header.emplace_back("complete");
  for (const MetricColumn& column : metric_columns()) {
    for (const char* suffix : {"_n", "_mean", "_sd", "_ci95_low", "_ci95_high"}) header.push_back(column.name + std::string(suffix));
  }
  std::string csv;
  add_row(csv, header);
  for (const ConditionAggregate& c : r.conditions) {
    std::vector<std::string> row = c.values;
    row.push_back(std::to_string(c.episodes));
    row.push_back(std::to_string(c.complete.size()));
    for (const MetricStatistics& s : c.metrics) {
      row.push_back(std::to_string(s.n));
      row.push_back(s.n ? format_number(s.mean) : "");
      row.push_back(number_field(s.sd));
      row.push_back(number_field(s.ci_low));
      row.push_back(number_field(s.ci_high));
    }
    add_row(csv, row);
  }
  return csv;
}

std::string condition_label(const Sweep& sweep, const std::vector<std::string>& values) {
  std::string label;
  for (std::size_t k = 0; k < values.size(); ++k) {
    const std::string& path = sweep.varied[k].path;
    const std::string value = path.starts_with("world.") ? std::filesystem::path(values[k]).stem().string() : values[k];
    label += (label.empty() ? "" : ", ") + path + "=" + value;
  }
  return label.empty() ? "all episodes" : label;
}

}  // namespace experiments::detail

#include "sweep_summary.hpp"

#include <fstream>
#include <map>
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

constexpr const char* kStatisticSuffixes[] = {"_n", "_mean", "_sd", "_ci95_low", "_ci95_high"};

void add_statistics(std::vector<std::string>& row, const MetricStatistics& s) {
  row.push_back(std::to_string(s.n));
  row.push_back(s.n ? format_number(s.mean) : "");
  row.push_back(number_field(s.sd));
  row.push_back(number_field(s.ci_low));
  row.push_back(number_field(s.ci_high));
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
    for (const char* suffix : kStatisticSuffixes) header.push_back(column.name + std::string(suffix));
  }
  std::string csv;
  add_row(csv, header);
  for (const ConditionAggregate& c : r.conditions) {
    std::vector<std::string> row = c.values;
    row.push_back(std::to_string(c.episodes));
    row.push_back(std::to_string(c.complete.size()));
    for (const MetricStatistics& s : c.metrics) add_statistics(row, s);
    add_row(csv, row);
  }
  return csv;
}

std::vector<PairedComparison> paired_comparisons(const SweepResults& r) {
  std::vector<PairedComparison> comparisons;
  if (r.sweep.varied.empty()) return comparisons;
  const std::string& reference_value = r.sweep.varied[0].values.front();
  // the complete episodes of each condition by seed
  std::vector<std::map<std::uint64_t, const EpisodeRecord*>> by_seed(r.conditions.size());
  for (std::size_t i = 0; i < r.episodes.size(); ++i) {
    if (is_complete_status(r.records[i].status)) by_seed[r.episodes[i].condition][r.episodes[i].seed] = &r.records[i];
  }
  for (std::size_t c = 0; c < r.conditions.size(); ++c) {
    const std::vector<std::string>& values = r.conditions[c].values;
    if (values[0] == reference_value) continue;
    std::vector<std::string> wanted = values;
    wanted[0] = reference_value;
    std::size_t reference = 0;
    while (reference < r.conditions.size() && r.conditions[reference].values != wanted) ++reference;
    if (reference == r.conditions.size()) continue;  // a grid always has it; kept safe for hand-made folders
    PairedComparison comparison{c, reference, 0, {}};
    for (const auto& [seed, record] : by_seed[c]) comparison.pairs += by_seed[reference].contains(seed);
    for (const MetricColumn& column : metric_columns()) {
      std::vector<double> differences;
      for (const auto& [seed, record] : by_seed[c]) {
        const auto match = by_seed[reference].find(seed);
        if (match == by_seed[reference].end()) continue;
        const std::optional<double> v = column_value(record->metrics, column);
        const std::optional<double> base = column_value(match->second->metrics, column);
        if (v && base) differences.push_back(*v - *base);
      }
      comparison.differences.push_back(describe(differences));
    }
    comparisons.push_back(std::move(comparison));
  }
  return comparisons;
}

std::string paired_csv(const SweepResults& r) {
  std::vector<std::string> header;
  for (const SweepParameter& p : r.sweep.varied) header.push_back(p.path);
  header.emplace_back("reference");
  header.emplace_back("pairs");
  for (const MetricColumn& column : metric_columns()) {
    if (column.wall_clock) continue;
    for (const char* suffix : kStatisticSuffixes) header.push_back(column.name + std::string("_diff") + suffix);
  }
  std::string csv;
  add_row(csv, header);
  for (const PairedComparison& p : paired_comparisons(r)) {
    std::vector<std::string> row = r.conditions[p.condition].values;
    row.push_back(r.conditions[p.reference].values[0]);
    row.push_back(std::to_string(p.pairs));
    for (std::size_t m = 0; m < metric_columns().size(); ++m) {
      if (!metric_columns()[m].wall_clock) add_statistics(row, p.differences[m]);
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

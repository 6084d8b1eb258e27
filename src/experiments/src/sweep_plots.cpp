#include "sweep_plots.hpp"

#include <algorithm>
#include <charconv>
#include <map>
#include <set>

#include "render/line_plot.hpp"

namespace experiments::detail {

namespace {

double clamp_fraction(double v) { return std::clamp(v, 0.0, 1.0); }

// A record's coverage at `t`: its last sample at or before t (its first before it starts).
double coverage_at(const std::vector<CoveragePoint>& samples, double t) {
  const auto after = std::upper_bound(samples.begin(), samples.end(), t,
                                      [](double time, const CoveragePoint& p) { return time < p.time_s; });
  return after == samples.begin() ? samples.front().coverage : std::prev(after)->coverage;
}

// Mean and 95% band of `values` into the series (fractions, clamped).
void add_point(render::PlotSeries& series, double x, const std::vector<double>& values) {
  const MetricStatistics s = describe(values);
  series.x.push_back(x);
  series.y.push_back(clamp_fraction(s.mean));
  series.low.push_back(clamp_fraction(s.ci_low.value_or(s.mean)));
  series.high.push_back(clamp_fraction(s.ci_high.value_or(s.mean)));
}

std::optional<double> as_number(const std::string& text) {
  double v = 0.0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || end != text.data() + text.size()) return std::nullopt;
  return v;
}

std::filesystem::path coverage_against_time(const SweepResults& r, const std::filesystem::path& dir) {
  render::LinePlot plot;
  plot.title = r.sweep.name + ": coverage (mean, 95% confidence band)";
  plot.x_title = "simulated time (s)";
  plot.y_title = "coverage (%)";
  plot.x_from_zero = true;
  for (const ConditionAggregate& c : r.conditions) {
    std::set<double> times;
    for (const EpisodeRecord* record : c.complete) {
      for (const CoveragePoint& p : record->coverage) times.insert(p.time_s);
    }
    render::PlotSeries series;
    series.label = condition_label(r.sweep, c.values);
    series.colour = render::series_colour(plot.series.size());
    for (double t : times) {
      std::vector<double> values;
      for (const EpisodeRecord* record : c.complete) {
        if (!record->coverage.empty()) values.push_back(coverage_at(record->coverage, t));
      }
      add_point(series, t, values);
    }
    if (!series.x.empty()) plot.series.push_back(std::move(series));
  }
  if (plot.series.empty()) return {};
  if (plot.series.size() == 1 && r.sweep.varied.empty()) plot.series[0].label.clear();
  const std::filesystem::path file = dir / "coverage_vs_time.png";
  render::write_line_plot_png(file, plot);
  return file;
}

std::filesystem::path final_coverage_against(const SweepResults& r, std::size_t k, const std::filesystem::path& dir) {
  const SweepParameter& varied = r.sweep.varied[k];
  // a numeric axis when every value is a number, else one slot per value in the order given
  std::vector<double> xs;
  for (const std::string& v : varied.values) {
    if (const std::optional<double> x = as_number(v)) xs.push_back(*x);
  }
  const bool numeric = xs.size() == varied.values.size();

  render::LinePlot plot;
  plot.title = r.sweep.name + ": final coverage against " + varied.path + " (mean, 95% CI)";
  plot.x_title = varied.path;
  plot.y_title = "final coverage (%)";
  if (!numeric) plot.x_categories = varied.values;

  // one series per combination of the other varied parameters, in grid order
  std::map<std::vector<std::string>, std::vector<std::pair<double, const ConditionAggregate*>>> lines;
  std::vector<std::vector<std::string>> order;
  for (const ConditionAggregate& c : r.conditions) {
    std::vector<std::string> others = c.values;
    others.erase(others.begin() + static_cast<std::ptrdiff_t>(k));
    const std::size_t slot = static_cast<std::size_t>(
        std::find(varied.values.begin(), varied.values.end(), c.values[k]) - varied.values.begin());
    if (!lines.contains(others)) order.push_back(others);
    lines[others].emplace_back(numeric ? xs[slot] : static_cast<double>(slot), &c);
  }
  Sweep others_only = r.sweep;
  others_only.varied.erase(others_only.varied.begin() + static_cast<std::ptrdiff_t>(k));
  for (const std::vector<std::string>& others : order) {
    std::vector<std::pair<double, const ConditionAggregate*>>& points = lines[others];
    std::stable_sort(points.begin(), points.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    render::PlotSeries series;
    series.label = others.empty() ? "" : condition_label(others_only, others);
    series.colour = render::series_colour(plot.series.size());
    series.markers = true;
    for (const auto& [x, c] : points) {
      std::vector<double> finals;
      for (const EpisodeRecord* record : c->complete) {
        if (const std::optional<double> v = column_value(record->metrics, metric_columns().front())) finals.push_back(*v);
      }
      if (!finals.empty()) add_point(series, x, finals);
    }
    if (!series.x.empty()) plot.series.push_back(std::move(series));
  }
  if (plot.series.empty()) return {};
  const std::filesystem::path file = dir / ("final_coverage_vs_" + varied.path + ".png");
  render::write_line_plot_png(file, plot);
  return file;
}

}  // namespace

std::vector<std::filesystem::path> write_sweep_plots(const SweepResults& results, const std::filesystem::path& dir) {
  std::vector<std::filesystem::path> files;
  if (std::filesystem::path f = coverage_against_time(results, dir); !f.empty()) files.push_back(f);
  for (std::size_t k = 0; k < results.sweep.varied.size(); ++k) {
    if (std::filesystem::path f = final_coverage_against(results, k, dir); !f.empty()) files.push_back(f);
  }
  return files;
}

}  // namespace experiments::detail

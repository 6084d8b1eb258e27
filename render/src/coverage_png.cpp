// coverage.png and the sweeps' line plots (render/line_plot.hpp): one drawing of axes, ticks,
// labels, curves, bands, markers and legend serves both; coverage.png is a one-curve plot.
#include "render/coverage_png.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "image_files.hpp"
#include "map_drawing.hpp"
#include "render/line_plot.hpp"

namespace render {
namespace {

void validate(std::span<const CoverageSample> samples, const CoveragePngOptions& options) {
  if (options.width < 200 || options.height < 150) {
    throw std::invalid_argument("coverage.png: the image must be at least 200 x 150 pixels");
  }
  if (samples.empty()) throw std::invalid_argument("coverage.png: no coverage samples");
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const CoverageSample& s = samples[i];
    const std::string where = "coverage.png: sample " + std::to_string(i);
    if (!std::isfinite(s.time_s)) throw std::invalid_argument(where + " has a non-finite time");
    if (i > 0 && s.time_s < samples[i - 1].time_s) {
      throw std::invalid_argument(where + " goes back in time (" + detail::fixed(s.time_s, 3) +
                                  " s after " + detail::fixed(samples[i - 1].time_s, 3) + " s)");
    }
    if (!(s.coverage >= 0.0 && s.coverage <= 1.0)) {
      throw std::invalid_argument(where + " has coverage " + detail::fixed(s.coverage, 3) +
                                  ", expected a fraction in [0, 1]");
    }
  }
}

void validate(const LinePlot& plot) {
  if (plot.width < 200 || plot.height < 150) {
    throw std::invalid_argument("line plot: the image must be at least 200 x 150 pixels");
  }
  std::size_t points = 0;
  for (std::size_t k = 0; k < plot.series.size(); ++k) {
    const PlotSeries& s = plot.series[k];
    const std::string series = "line plot: series " + std::to_string(k) + (s.label.empty() ? "" : " (" + s.label + ")");
    if (s.y.size() != s.x.size()) throw std::invalid_argument(series + ": x and y differ in size");
    const bool bounded = !s.low.empty() || !s.high.empty();
    if (bounded && (s.low.size() != s.x.size() || s.high.size() != s.x.size())) {
      throw std::invalid_argument(series + ": low and high need one value per point");
    }
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      const std::string where = series + ", point " + std::to_string(i);
      const bool finite = std::isfinite(s.x[i]) && std::isfinite(s.y[i]) &&
                          (!bounded || (std::isfinite(s.low[i]) && std::isfinite(s.high[i])));
      if (!finite) throw std::invalid_argument(where + ": a value is not finite");
      if (i > 0 && s.x[i] < s.x[i - 1]) throw std::invalid_argument(where + ": x goes backwards");
      if (plot.y_fraction) {
        for (double v : bounded ? std::vector<double>{s.y[i], s.low[i], s.high[i]} : std::vector<double>{s.y[i]}) {
          if (!(v >= 0.0 && v <= 1.0)) {
            throw std::invalid_argument(where + ": " + detail::fixed(v, 3) + ", expected a fraction in [0, 1]");
          }
        }
      }
    }
    points += s.x.size();
  }
  if (points == 0) throw std::invalid_argument("line plot: no points");
}

// A round tick spacing (1, 2 or 5 times a power of ten) giving about `count` ticks over `range`.
double tick_step(double range, int count) {
  const double raw = range / count;
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / magnitude;
  return magnitude * (f <= 1.0 ? 1.0 : f <= 2.0 ? 2.0 : f <= 5.0 ? 5.0 : 10.0);
}

int decimals_for(double step) { return step >= 1.0 ? 0 : static_cast<int>(std::ceil(-std::log10(step))); }

// A tick's value with the step's decimals; a tick at zero reached from below is "0", not "-0.00".
std::string tick_label(double value, double step) {
  return detail::fixed(std::fabs(value) < 1e-9 * step ? 0.0 : value, decimals_for(step));
}

const cv::Scalar kInk(40, 40, 40);
const cv::Scalar kGrid(225, 225, 225);
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
constexpr double kLabelScale = 0.45;

void put_centred(cv::Mat& image, const std::string& text, cv::Point centre, double scale) {
  int baseline = 0;
  const cv::Size size = cv::getTextSize(text, kFont, scale, 1, &baseline);
  cv::putText(image, text, centre + cv::Point(-size.width / 2, size.height / 2), kFont, scale, kInk, 1,
              cv::LINE_AA);
}

// The value ranges of the axes: x over the data (categories: one slot each; a time axis starts
// at 0 at the latest), y over [0, 1] for fractions, else over the data.
struct Ranges {
  double x_lo = 0.0, x_hi = 1.0, y_lo = 0.0, y_hi = 1.0;
};

Ranges ranges_of(const LinePlot& plot) {
  double x_lo = INFINITY, x_hi = -INFINITY, y_lo = INFINITY, y_hi = -INFINITY;
  for (const PlotSeries& s : plot.series) {
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      x_lo = std::min(x_lo, s.x[i]);
      x_hi = std::max(x_hi, s.x[i]);
      y_lo = std::min({y_lo, s.y[i], s.low.empty() ? s.y[i] : s.low[i]});
      y_hi = std::max({y_hi, s.y[i], s.high.empty() ? s.y[i] : s.high[i]});
    }
  }
  Ranges r;
  if (!plot.x_categories.empty()) {
    r.x_lo = -0.5;
    r.x_hi = static_cast<double>(plot.x_categories.size()) - 0.5;
  } else if (plot.x_from_zero) {
    r.x_lo = std::min(0.0, x_lo);
    r.x_hi = x_hi > x_lo ? x_hi : x_lo + 1.0;
  } else {
    const double pad = x_hi > x_lo ? 0.05 * (x_hi - x_lo) : 1.0;
    r.x_lo = x_lo - pad;
    r.x_hi = x_hi + pad;
  }
  if (!plot.y_fraction) {
    const double pad = y_hi > y_lo ? 0.05 * (y_hi - y_lo) : 1.0;
    r.y_lo = y_lo - pad;
    r.y_hi = y_hi + pad;
  }
  return r;
}

cv::Scalar lighter(const Rgb& c, double keep) {
  const auto mix = [&](std::uint8_t v) { return static_cast<std::uint8_t>(std::lround(255.0 - keep * (255.0 - v))); };
  return detail::to_bgr(Rgb{mix(c.r), mix(c.g), mix(c.b)});
}

void draw_plot(const std::filesystem::path& path, const LinePlot& plot) {
  cv::Mat image(plot.height, plot.width, CV_8UC3, cv::Scalar(255, 255, 255));
  const cv::Rect frame(70, 40, plot.width - 70 - 25, plot.height - 40 - 55);
  const Ranges r = ranges_of(plot);
  const auto x_of = [&](double x) {
    return frame.x + static_cast<int>(std::lround((x - r.x_lo) / (r.x_hi - r.x_lo) * frame.width));
  };
  const auto y_of = [&](double y) {
    return frame.y + frame.height - static_cast<int>(std::lround((y - r.y_lo) / (r.y_hi - r.y_lo) * frame.height));
  };

  // grid lines and tick labels
  if (plot.x_categories.empty()) {
    const double step = tick_step(r.x_hi - r.x_lo, 6);
    for (double x = std::ceil(r.x_lo / step) * step; x <= r.x_hi + 1e-9 * step; x += step) {
      cv::line(image, {x_of(x), frame.y}, {x_of(x), frame.y + frame.height}, kGrid, 1);
      put_centred(image, tick_label(x, step), {x_of(x), frame.y + frame.height + 14}, kLabelScale);
    }
  } else {
    for (std::size_t i = 0; i < plot.x_categories.size(); ++i) {
      const double x = static_cast<double>(i);
      cv::line(image, {x_of(x), frame.y}, {x_of(x), frame.y + frame.height}, kGrid, 1);
      put_centred(image, plot.x_categories[i], {x_of(x), frame.y + frame.height + 14}, kLabelScale);
    }
  }
  if (plot.y_fraction) {
    for (int percent = 0; percent <= 100; percent += 20) {
      const int y = y_of(percent / 100.0);
      cv::line(image, {frame.x, y}, {frame.x + frame.width, y}, kGrid, 1);
      put_centred(image, std::to_string(percent), {frame.x - 20, y}, kLabelScale);
    }
  } else {
    const double step = tick_step(r.y_hi - r.y_lo, 5);
    for (double y = std::ceil(r.y_lo / step) * step; y <= r.y_hi + 1e-9 * step; y += step) {
      cv::line(image, {frame.x, y_of(y)}, {frame.x + frame.width, y_of(y)}, kGrid, 1);
      put_centred(image, tick_label(y, step), {frame.x - 30, y_of(y)}, kLabelScale);
    }
  }

  // bands first (pale, so that every curve stays visible over them), then curves and markers
  for (const PlotSeries& s : plot.series) {
    if (s.markers || s.low.empty() || s.x.size() < 2) continue;
    std::vector<cv::Point> band;
    for (std::size_t i = 0; i < s.x.size(); ++i) band.emplace_back(x_of(s.x[i]), y_of(s.high[i]));
    for (std::size_t i = s.x.size(); i-- > 0;) band.emplace_back(x_of(s.x[i]), y_of(s.low[i]));
    cv::Mat layer = image.clone();
    cv::fillPoly(layer, std::vector<std::vector<cv::Point>>{band}, lighter(s.colour, 0.35), cv::LINE_AA);
    cv::addWeighted(layer, 0.6, image, 0.4, 0.0, image);
  }
  for (const PlotSeries& s : plot.series) {
    const cv::Scalar colour = detail::to_bgr(s.colour);
    std::vector<cv::Point> curve;
    for (std::size_t i = 0; i < s.x.size(); ++i) curve.emplace_back(x_of(s.x[i]), y_of(s.y[i]));
    if (curve.size() == 1 || s.markers) {
      for (std::size_t i = 0; i < curve.size(); ++i) {
        if (s.markers && !s.low.empty()) {
          const int lo = y_of(s.low[i]), hi = y_of(s.high[i]);
          cv::line(image, {curve[i].x, lo}, {curve[i].x, hi}, colour, 1, cv::LINE_AA);
          cv::line(image, {curve[i].x - 4, lo}, {curve[i].x + 4, lo}, colour, 1, cv::LINE_AA);
          cv::line(image, {curve[i].x - 4, hi}, {curve[i].x + 4, hi}, colour, 1, cv::LINE_AA);
        }
        cv::circle(image, curve[i], s.markers ? 4 : 3, colour, cv::FILLED, cv::LINE_AA);
      }
    }
    if (curve.size() > 1) cv::polylines(image, curve, false, colour, 2, cv::LINE_AA);
  }
  cv::rectangle(image, frame, kInk, 1);

  // axis titles (the y title is drawn flat, then turned) and the figure title
  put_centred(image, plot.x_title, {frame.x + frame.width / 2, plot.height - 18}, 0.5);
  cv::Mat y_title(24, frame.height, CV_8UC3, cv::Scalar(255, 255, 255));
  put_centred(y_title, plot.y_title, {y_title.cols / 2, y_title.rows / 2}, 0.5);
  cv::rotate(y_title, y_title, cv::ROTATE_90_COUNTERCLOCKWISE);
  y_title.copyTo(image(cv::Rect(8, frame.y, y_title.cols, y_title.rows)));
  put_centred(image, plot.title, {plot.width / 2, 20}, 0.6);

  // the legend, top left inside the frame, one row per labelled series
  int row = 0;
  for (const PlotSeries& s : plot.series) {
    if (s.label.empty()) continue;
    const cv::Point at(frame.x + 10, frame.y + 14 + 16 * row++);
    cv::line(image, at, at + cv::Point(20, 0), detail::to_bgr(s.colour), 2, cv::LINE_AA);
    cv::putText(image, s.label, at + cv::Point(26, 5), kFont, kLabelScale, kInk, 1, cv::LINE_AA);
  }
  detail::write_png(path, image);
}

}  // namespace

Rgb series_colour(std::size_t index) {
  static const Rgb palette[] = {{30, 110, 250}, {230, 90, 20},  {40, 160, 60},  {200, 30, 40},  {140, 80, 200},
                                {140, 90, 60},  {220, 90, 180}, {110, 110, 110}, {170, 170, 20}, {20, 180, 200}};
  return palette[index % std::size(palette)];
}

void write_line_plot_png(const std::filesystem::path& path, const LinePlot& plot) {
  validate(plot);
  draw_plot(path, plot);
}

void write_coverage_png(const std::filesystem::path& path, std::span<const CoverageSample> samples,
                        const CoveragePngOptions& options) {
  validate(samples, options);
  LinePlot plot;
  plot.title = options.title;
  plot.x_title = "simulated time (s)";
  plot.y_title = "coverage (%)";
  plot.width = options.width;
  plot.height = options.height;
  plot.x_from_zero = true;
  PlotSeries curve;
  curve.colour = options.line;
  for (const CoverageSample& s : samples) {
    curve.x.push_back(s.time_s);
    curve.y.push_back(s.coverage);
  }
  plot.series.push_back(std::move(curve));
  draw_plot(path, plot);
}

}  // namespace render

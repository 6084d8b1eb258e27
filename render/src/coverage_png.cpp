#include "render/coverage_png.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "image_files.hpp"
#include "map_drawing.hpp"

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

// A round tick spacing (1, 2 or 5 times a power of ten) giving about `count` ticks over `range`.
double tick_step(double range, int count) {
  const double raw = range / count;
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / magnitude;
  return magnitude * (f <= 1.0 ? 1.0 : f <= 2.0 ? 2.0 : f <= 5.0 ? 5.0 : 10.0);
}

int decimals_for(double step) { return step >= 1.0 ? 0 : static_cast<int>(std::ceil(-std::log10(step))); }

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

}  // namespace

void write_coverage_png(const std::filesystem::path& path, std::span<const CoverageSample> samples,
                        const CoveragePngOptions& options) {
  validate(samples, options);
  cv::Mat image(options.height, options.width, CV_8UC3, cv::Scalar(255, 255, 255));
  const cv::Rect plot(70, 40, options.width - 70 - 25, options.height - 40 - 55);

  const double t_end = samples.back().time_s > samples.front().time_s
                           ? samples.back().time_s
                           : samples.front().time_s + 1.0;
  const double t_begin = std::min(0.0, samples.front().time_s);
  const auto x_of = [&](double t) {
    return plot.x + static_cast<int>(std::lround((t - t_begin) / (t_end - t_begin) * plot.width));
  };
  const auto y_of = [&](double c) { return plot.y + plot.height - static_cast<int>(std::lround(c * plot.height)); };

  // grid lines and tick labels: time along x, coverage in percent along y
  const double t_step = tick_step(t_end - t_begin, 6);
  for (double t = std::ceil(t_begin / t_step) * t_step; t <= t_end + 1e-9 * t_step; t += t_step) {
    cv::line(image, {x_of(t), plot.y}, {x_of(t), plot.y + plot.height}, kGrid, 1);
    put_centred(image, detail::fixed(t, decimals_for(t_step)), {x_of(t), plot.y + plot.height + 14}, kLabelScale);
  }
  for (int percent = 0; percent <= 100; percent += 20) {
    const int y = y_of(percent / 100.0);
    cv::line(image, {plot.x, y}, {plot.x + plot.width, y}, kGrid, 1);
    put_centred(image, std::to_string(percent), {plot.x - 20, y}, kLabelScale);
  }
  cv::rectangle(image, plot, kInk, 1);

  // axis titles (the y title is drawn flat, then turned) and the figure title
  put_centred(image, "simulated time (s)", {plot.x + plot.width / 2, options.height - 18}, 0.5);
  cv::Mat y_title(24, plot.height, CV_8UC3, cv::Scalar(255, 255, 255));
  put_centred(y_title, "coverage (%)", {y_title.cols / 2, y_title.rows / 2}, 0.5);
  cv::rotate(y_title, y_title, cv::ROTATE_90_COUNTERCLOCKWISE);
  y_title.copyTo(image(cv::Rect(8, plot.y, y_title.cols, y_title.rows)));
  put_centred(image, options.title, {options.width / 2, 20}, 0.6);

  // the curve
  std::vector<cv::Point> curve;
  curve.reserve(samples.size());
  for (const CoverageSample& s : samples) curve.emplace_back(x_of(s.time_s), y_of(s.coverage));
  if (curve.size() == 1) {
    cv::circle(image, curve[0], 3, detail::to_bgr(options.line), cv::FILLED, cv::LINE_AA);
  } else {
    cv::polylines(image, curve, false, detail::to_bgr(options.line), 2, cv::LINE_AA);
  }
  detail::write_png(path, image);
}

}  // namespace render

#include "frame_overlay.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "image_files.hpp"
#include "map_drawing.hpp"

namespace render::detail {
namespace {

constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
const cv::Scalar kTextColour(255, 255, 255);
const cv::Scalar kFrameColour(235, 235, 235);
constexpr double kShade = 0.4;  // background behind overlays keeps this much of the scene

std::string join(const std::vector<std::string>& parts, const char* separator) {
  std::string out;
  for (const std::string& part : parts) {
    if (!out.empty()) out += separator;
    out += part;
  }
  return out;
}

// Shortens `line` with "..." until it fits `width` pixels (glyph widths vary, so guess, check).
std::string fit(std::string line, double scale, int width) {
  int baseline = 0;
  for (int drawn = cv::getTextSize(line, kFont, scale, 1, &baseline).width; drawn > width && line.size() > 3;
       drawn = cv::getTextSize(line, kFont, scale, 1, &baseline).width) {
    const std::size_t keep = std::min(line.size() - 4, line.size() * width / drawn);
    line = line.substr(0, keep) + "...";
  }
  return line;
}

void shade(cv::Mat& frame, const cv::Rect& area) {
  const cv::Rect clipped = area & cv::Rect(0, 0, frame.cols, frame.rows);
  if (!clipped.empty()) frame(clipped) *= kShade;
}

void draw_text(cv::Mat& frame, const FrameState& state, const FrameLayout& layout) {
  const std::vector<std::string> lines = overlay_lines(state);
  int baseline = 0;
  const cv::Size glyph = cv::getTextSize("Hg", kFont, layout.font_scale, 1, &baseline);
  const int line_h = static_cast<int>(std::lround(glyph.height * 1.8));
  const int pad = std::max(2, line_h / 4);
  const int max_lines = std::max(1, (layout.text.height - 2 * pad) / line_h);

  std::vector<std::string> shown;
  int widest = 0;
  for (std::size_t i = 0; i < lines.size() && static_cast<int>(i) < max_lines; ++i) {
    shown.push_back(fit(lines[i], layout.font_scale, layout.text.width - 2 * pad));
    widest = std::max(widest, cv::getTextSize(shown.back(), kFont, layout.font_scale, 1, &baseline).width);
  }
  shade(frame, cv::Rect(layout.text.x, layout.text.y, widest + 2 * pad,
                        static_cast<int>(shown.size()) * line_h + pad));
  for (std::size_t i = 0; i < shown.size(); ++i) {
    const cv::Point origin(layout.text.x + pad, layout.text.y + pad + glyph.height + static_cast<int>(i) * line_h);
    cv::putText(frame, shown[i], origin, kFont, layout.font_scale, kTextColour, 1, cv::LINE_AA);
  }
}

void draw_map_inset(cv::Mat& frame, const FrameState& state, const FrameLayout& layout, const MapStyle& style) {
  shade(frame, layout.map_inset);
  cv::Mat inset = frame(layout.map_inset);
  draw_map(inset, state.map, style);
  cv::rectangle(frame, layout.map_inset, kFrameColour, 1);
}

void label_topdown(cv::Mat& frame, const FrameLayout& layout) {
  cv::rectangle(frame, layout.topdown, kFrameColour, 1);
  const double scale = 0.8 * layout.font_scale;
  int baseline = 0;
  const cv::Size size = cv::getTextSize("ground truth", kFont, scale, 1, &baseline);
  cv::putText(frame, "ground truth", layout.topdown.tl() + cv::Point(3, size.height + 3), kFont, scale,
              kTextColour, 1, cv::LINE_AA);
}

}  // namespace

std::vector<std::string> overlay_lines(const FrameState& state) {
  std::string first = "t " + fixed(state.sim_time, 2) + " s";
  if (!state.text.cognitive_model.empty()) first += "   model: " + state.text.cognitive_model;
  if (!std::isnan(state.coverage)) first += "   " + coverage_label(state.coverage);
  std::vector<std::string> lines{first};
  if (!state.text.behavior.empty()) lines.push_back("behavior: " + state.text.behavior);
  if (!state.text.winning_percepts.empty()) lines.push_back("percepts: " + join(state.text.winning_percepts, ", "));
  if (!state.text.emotion.empty()) lines.push_back("emotion: " + state.text.emotion);
  lines.insert(lines.end(), state.text.extra_lines.begin(), state.text.extra_lines.end());
  return lines;
}

void draw_overlays(cv::Mat& frame, const FrameState& state, const FrameLayout& layout,
                   const RecorderOptions& options) {
  if (options.show_topdown) label_topdown(frame, layout);
  if (options.show_map_inset && state.map.grid.width > 0) draw_map_inset(frame, state, layout, options.map_style);
  if (options.show_text) draw_text(frame, state, layout);
}

}  // namespace render::detail

#pragma once
// Line plots as PNG, for sweeps: several curves with shaded bands (coverage against time per
// condition), or points with error bars against a parameter, numeric or categorical (final
// coverage against sonar noise, against the model). coverage.png is the one-curve case: both
// share the axes, ticks and labels. Plain OpenCV drawing; needs no GL.
#include <filesystem>
#include <string>
#include <vector>

#include "render/map_style.hpp"

namespace render {

struct PlotSeries {
  std::string label;                      // in the legend; no legend when every label is empty
  Rgb colour{30, 110, 250};
  std::vector<double> x;                  // increasing
  std::vector<double> y;
  // Empty, or one per point: a shaded band (a curve) or error bars (points with markers).
  std::vector<double> low;
  std::vector<double> high;
  bool markers = false;                   // a marker at each point, error bars instead of a band
};

struct LinePlot {
  std::string title;
  std::string x_title;
  std::string y_title;
  // Non-empty: a categorical x axis, category i at x = i, labelled with its name.
  std::vector<std::string> x_categories;
  bool y_fraction = true;                 // y is a fraction in [0, 1], labelled in percent
  bool x_from_zero = false;               // x starts at 0 (time); else it spans the data, padded
  std::vector<PlotSeries> series;
  int width = 800;
  int height = 500;
};

// A colour of a fixed palette, distinct for the first ten series.
Rgb series_colour(std::size_t index);

// Throws std::invalid_argument naming the series and point for no points at all, sizes that do
// not match, values that are not finite, x going backwards, fractions outside [0, 1] when
// y_fraction, or an image smaller than 200 x 150; std::runtime_error naming the file when it
// cannot be written.
void write_line_plot_png(const std::filesystem::path& path, const LinePlot& plot);

}  // namespace render

#include "render/map_error_png.hpp"

#include <algorithm>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

#include "image_files.hpp"

namespace render {

namespace {
cv::Vec3b bgr(const Rgb& c) { return {c.b, c.g, c.r}; }
}  // namespace

ImageSize write_map_error_png(const std::filesystem::path& path, const MapErrorGrid& grid, const std::string& banner,
                              const MapPngOptions& options, const MapErrorStyle& style) {
  MapGrid shape;
  shape.width = grid.width;
  shape.height = grid.height;
  const ImageSize size = map_png_size(shape, options);  // checks the options and the size
  if (grid.cells.size() != static_cast<std::size_t>(grid.width) * static_cast<std::size_t>(grid.height)) {
    throw std::invalid_argument("map_error.png: " + std::to_string(grid.cells.size()) + " cells, expected width * height = " +
                                std::to_string(static_cast<std::size_t>(grid.width) * grid.height));
  }
  const cv::Vec3b colours[] = {bgr(style.unknown), bgr(style.right_free), bgr(style.right_occupied),
                               bgr(style.false_free), bgr(style.false_occupied)};
  cv::Mat cells(grid.height, grid.width, CV_8UC3);
  for (int row = 0; row < grid.height; ++row) {
    auto* out = cells.ptr<cv::Vec3b>(grid.height - 1 - row);  // top row first
    for (int col = 0; col < grid.width; ++col) {
      const auto v = static_cast<std::size_t>(grid.cells[static_cast<std::size_t>(row) * grid.width + col]);
      if (v >= std::size(colours)) throw std::invalid_argument("map_error.png: cell " + std::to_string(row * grid.width + col) + " has no verdict");
      out[col] = colours[v];
    }
  }
  cv::Mat image(size.height, size.width, CV_8UC3, cv::Scalar(255, 255, 255));
  cv::Mat map_area = image(cv::Rect(0, options.banner_px, size.width, size.height - options.banner_px));
  cv::resize(cells, map_area, map_area.size(), 0, 0, cv::INTER_NEAREST);
  if (options.banner_px > 0) {
    const double font_scale = std::clamp(options.banner_px / 40.0, 0.3, 1.0);
    cv::putText(image, banner, cv::Point(6, options.banner_px * 3 / 4), cv::FONT_HERSHEY_SIMPLEX, font_scale,
                cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  }
  detail::write_png(path, image);
  return size;
}

}  // namespace render

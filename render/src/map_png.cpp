#include "render/map_png.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

#include "image_files.hpp"
#include "map_drawing.hpp"

namespace render {

ImageSize map_png_size(const MapGrid& grid, const MapPngOptions& options) {
  if (options.max_side_px < 1 || options.banner_px < 0) {
    throw std::invalid_argument("map.png: max_side_px must be >= 1 and banner_px >= 0");
  }
  if (grid.width <= 0 || grid.height <= 0) {
    throw std::invalid_argument("map.png: the map is empty (width and height must be > 0)");
  }
  const int cell_px = std::max(1, options.max_side_px / std::max(grid.width, grid.height));
  return {grid.width * cell_px, grid.height * cell_px + options.banner_px};
}

ImageSize write_map_png(const std::filesystem::path& path, const MapOverlay& map, double coverage,
                        const MapPngOptions& options) {
  const ImageSize size = map_png_size(map.grid, options);
  detail::validate_map(map, "map.png");
  if (!std::isnan(coverage) && !(coverage >= 0.0 && coverage <= 1.0)) {
    throw std::invalid_argument("map.png: coverage must be a fraction in [0, 1] or NaN, not " +
                                detail::fixed(coverage, 3));
  }

  cv::Mat image(size.height, size.width, CV_8UC3, cv::Scalar(255, 255, 255));
  cv::Mat map_area = image(cv::Rect(0, options.banner_px, size.width, size.height - options.banner_px));
  detail::draw_map(map_area, map, options.style);

  if (options.banner_px > 0) {
    const double font_scale = std::clamp(options.banner_px / 40.0, 0.3, 1.0);
    cv::putText(image, detail::coverage_label(coverage), cv::Point(6, options.banner_px * 3 / 4),
                cv::FONT_HERSHEY_SIMPLEX, font_scale, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  }
  detail::write_png(path, image);
  return size;
}

}  // namespace render

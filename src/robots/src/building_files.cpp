// write_building: the map_server pair, the image (0 occupied, 254 free, as map_saver writes)
// before the YAML that names it, each complete or absent.
#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <system_error>

#include <unistd.h>

#include "building_grid.hpp"
#include "png_file.hpp"
#include "robots/building_generator.hpp"

namespace robots {
namespace {

using detail::number;

// "<stem>.tmp<pid><ext>" beside the file (the extension stays last; two processes writing the
// same plan do not share one), renamed when complete.
void write_atomically(const std::filesystem::path& path, const std::string& content) {
  std::filesystem::path temporary = path;
  temporary.replace_filename(path.stem().string() + ".tmp" + std::to_string(::getpid()) + path.extension().string());
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
    out.close();
    if (!out) {
      std::error_code ignored;
      std::filesystem::remove(temporary, ignored);
      throw std::runtime_error(path.string() + ": cannot write the file");
    }
  }
  std::error_code error;
  std::filesystem::rename(temporary, path, error);
  if (error) {
    std::filesystem::remove(temporary, error);
    throw std::runtime_error(path.string() + ": cannot write the file (" + error.message() + ")");
  }
}

}  // namespace

void write_building(const BuildingPlan& plan, const BuildingSpec& spec, const std::filesystem::path& yaml_path) {
  const OccupancyMap& map = plan.map;
  std::filesystem::path image = yaml_path;
  image.replace_extension(".png");
  if (yaml_path.extension() != ".yaml") throw std::invalid_argument(yaml_path.string() + ": expected a file name ending in .yaml");
  // the YAML names the image bare: nothing its parser would read as a comment or a quote
  if (image.filename().string().find_first_of("#\"'\r\n") != std::string::npos) {
    throw std::invalid_argument(yaml_path.string() + ": expected a file name without '#', quotes or line breaks");
  }
  if (!yaml_path.parent_path().empty()) {
    std::error_code error;
    std::filesystem::create_directories(yaml_path.parent_path(), error);
    if (error) throw std::runtime_error(yaml_path.parent_path().string() + ": cannot make the folder (" + error.message() + ")");
  }

  std::vector<std::uint8_t> levels(map.cells.size());
  for (std::size_t i = 0; i < levels.size(); ++i) levels[i] = map.cells[i] == MapCell::free ? 254 : 0;
  write_atomically(image, detail::grey_png(map.width, map.height, levels));

  const Pose2D& s = plan.start;
  const std::string yaml =
      "# cera world generate --width-m " + number(spec.width_m) + " --height-m " + number(spec.height_m) + " --seed " +
      std::to_string(spec.seed) + " --speckle " + number(spec.speckle) + "\n" +
      "image: " + image.filename().string() + "\n" +
      "resolution: " + number(map.resolution) + "\n" +
      "origin: [" + number(map.origin.x) + ", " + number(map.origin.y) + ", " + number(map.origin.theta) + "]\n" +
      "negate: 0\n"
      "occupied_thresh: " + number(map.occupied_thresh) + "\n" +
      "free_thresh: " + number(map.free_thresh) + "\n" +
      "start_pose: [" + number(s.x) + ", " + number(s.y) + ", " + number(s.theta) + "]\n";
  write_atomically(yaml_path, yaml);
}

}  // namespace robots

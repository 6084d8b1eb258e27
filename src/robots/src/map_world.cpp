// Floor plan -> MJCF: blocked pixels merged into rectangles, each a wall box; an outer wall
// where the image's edge is free; the shared scene and the robot by absolute includes.
#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "robots/map_world.hpp"
#include "robots/world.hpp"

namespace robots {
namespace {

// A wall box in the map's own frame (x along the image's columns, y up its rows, metres).
struct LocalBox {
  double x0, y0, x1, y1;
};

std::string xml_escape(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += c;
    }
  }
  return out;
}

// Runs of free pixels along one image edge; `blocked(i)` tells pixel i of that edge.
template <typename Blocked>
std::vector<std::pair<int, int>> free_runs(int length, Blocked blocked) {
  std::vector<std::pair<int, int>> runs;
  for (int i = 0; i < length;) {
    if (blocked(i)) {
      ++i;
      continue;
    }
    const int begin = i;
    while (i < length && !blocked(i)) ++i;
    runs.emplace_back(begin, i - 1);
  }
  return runs;
}

// Outer wall pieces just outside the image, along each run of free edge pixels, overlapping
// the neighbouring wall pixel (or the corner) so no diagonal gap is left.
std::vector<LocalBox> outer_wall(const OccupancyMap& map, double t) {
  const double res = map.resolution;
  const double w = map.width * res, h = map.height * res;
  auto span = [&](int first, int last, int count) {
    const double lo = first == 0 ? -t : (first - 1) * res;
    const double hi = last == count - 1 ? count * res + t : (last + 2) * res;
    return std::pair{lo, hi};
  };
  std::vector<LocalBox> boxes;
  for (auto [a, b] : free_runs(map.width, [&](int c) { return map.blocked(0, c); })) {
    const auto [x0, x1] = span(a, b, map.width);
    boxes.push_back({x0, h, x1, h + t});  // top edge (image row 0)
  }
  for (auto [a, b] : free_runs(map.width, [&](int c) { return map.blocked(map.height - 1, c); })) {
    const auto [x0, x1] = span(a, b, map.width);
    boxes.push_back({x0, -t, x1, 0.0});
  }
  // columns: index runs bottom-up so that spans grow with y
  auto row_of = [&](int i) { return map.height - 1 - i; };
  for (auto [a, b] : free_runs(map.height, [&](int i) { return map.blocked(row_of(i), 0); })) {
    const auto [y0, y1] = span(a, b, map.height);
    boxes.push_back({-t, y0, 0.0, y1});
  }
  for (auto [a, b] : free_runs(map.height, [&](int i) { return map.blocked(row_of(i), map.width - 1); })) {
    const auto [y0, y1] = span(a, b, map.height);
    boxes.push_back({w, y0, w + t, y1});
  }
  return boxes;
}

struct WallBox {
  std::string name;
  LocalBox box;
};

// The box's centre in the world.
std::pair<double, double> world_center(const LocalBox& box, const OccupancyMap& map) {
  const double cx = (box.x0 + box.x1) / 2.0, cy = (box.y0 + box.y1) / 2.0;
  const double c = std::cos(map.origin.theta), s = std::sin(map.origin.theta);
  return {map.origin.x + c * cx - s * cy, map.origin.y + s * cx + c * cy};
}

void write_box(std::ostringstream& xml, const WallBox& wall, const OccupancyMap& map, double height) {
  const auto [x, y] = world_center(wall.box, map);
  char line[400];
  std::snprintf(line, sizeof line,
                "      <geom name=\"%s\" class=\"wall\" pos=\"%.6f %.6f %.6f\" euler=\"0 0 %.6f\" "
                "size=\"%.6f %.6f %.6f\"/>\n",
                wall.name.c_str(), x, y, height / 2.0, map.origin.theta * 180.0 / std::numbers::pi,
                (wall.box.x1 - wall.box.x0) / 2.0, (wall.box.y1 - wall.box.y0) / 2.0, height / 2.0);
  xml << line;
}

// MuJoCo 2.2.2 tests every geom of the world body against every body, with no spatial
// pruning, so a map's hundreds of wall boxes would cost the robot thousands of geom-pair tests
// a step. Static bodies holding the walls of one tile each let its broadphase skip the
// distant ones.
void write_tiles(std::ostringstream& xml, const std::vector<WallBox>& walls, const OccupancyMap& map,
                 double height, double tile_size) {
  std::map<std::pair<long, long>, std::vector<const WallBox*>> tiles;
  for (const WallBox& wall : walls) {
    const auto [x, y] = world_center(wall.box, map);
    tiles[{static_cast<long>(std::floor(x / tile_size)), static_cast<long>(std::floor(y / tile_size))}].push_back(&wall);
  }
  for (const auto& [tile, members] : tiles) {
    xml << "    <body name=\"map_tile_" << tile.first << "_" << tile.second << "\">\n";
    for (const WallBox* wall : members) write_box(xml, *wall, map, height);
    xml << "    </body>\n";
  }
}

}  // namespace

std::vector<PixelRect> merge_wall_pixels(const OccupancyMap& map) {
  std::vector<bool> taken(map.cells.size(), false);
  auto free_to_take = [&](int r, int c) {
    return map.blocked(r, c) && !taken[static_cast<std::size_t>(r) * map.width + c];
  };
  std::vector<PixelRect> rects;
  for (int r = 0; r < map.height; ++r) {
    for (int c = 0; c < map.width; ++c) {
      if (!free_to_take(r, c)) continue;
      int cols = 1;
      while (c + cols < map.width && free_to_take(r, c + cols)) ++cols;
      int rows = 1;
      for (; r + rows < map.height; ++rows) {
        bool whole_run = true;
        for (int k = 0; k < cols && whole_run; ++k) whole_run = free_to_take(r + rows, c + k);
        if (!whole_run) break;
      }
      for (int dr = 0; dr < rows; ++dr) {
        for (int k = 0; k < cols; ++k) taken[static_cast<std::size_t>(r + dr) * map.width + c + k] = true;
      }
      rects.push_back(PixelRect{r, c, rows, cols});
    }
  }
  return rects;
}

std::string map_world_mjcf(const OccupancyMap& map, const MapWorldOptions& options) {
  const std::filesystem::path models =
      options.models_dir.empty() ? World::models_dir() : options.models_dir;
  std::ostringstream xml;
  xml << "<mujoco model=\"" << xml_escape(map.yaml_path.stem().string()) << "\">\n"
      << "  <!-- generated by robots::map_world_mjcf from " << xml_escape(map.yaml_path.string())
      << " -->\n"
      << "  <include file=\"" << xml_escape((models / "pioneer3dx.xml").string()) << "\"/>\n"
      << "  <include file=\"" << xml_escape((models / "scene.xml").string()) << "\"/>\n";
  if (map.start_pose) {
    char data[160];
    std::snprintf(data, sizeof data, "%.9g %.9g %.9g", map.start_pose->x, map.start_pose->y,
                  map.start_pose->theta);
    xml << "  <custom>\n    <numeric name=\"start_pose\" data=\"" << data << "\"/>\n  </custom>\n";
  }
  xml << "  <worldbody>\n";
  const double res = map.resolution;
  const std::vector<PixelRect> rects = merge_wall_pixels(map);
  if (rects.size() > kMaxMapWallBoxes) {
    throw std::runtime_error(map.yaml_path.string() + ": the image's walls make " + std::to_string(rects.size()) +
                             " boxes (at most " + std::to_string(kMaxMapWallBoxes) +
                             "): expected a floor plan, not noise; simplify it or lower its resolution");
  }
  std::vector<WallBox> walls;
  for (const PixelRect& r : rects) {
    walls.push_back({"map_wall_" + std::to_string(walls.size()),
                     LocalBox{r.col * res, (map.height - r.row - r.rows) * res, (r.col + r.cols) * res,
                              (map.height - r.row) * res}});
  }
  int outer = 0;
  for (const LocalBox& box : outer_wall(map, options.outer_wall_thickness)) {
    walls.push_back({"map_outer_wall_" + std::to_string(outer++), box});
  }
  if (static_cast<int>(walls.size()) > options.tile_above_walls && options.tile_size > 0.0) {
    write_tiles(xml, walls, map, options.wall_height, options.tile_size);
  } else {
    for (const WallBox& wall : walls) write_box(xml, wall, map, options.wall_height);
  }
  xml << "  </worldbody>\n</mujoco>\n";
  return xml.str();
}

}  // namespace robots

// The map_server YAML (a small strict parser: flat "key: value" lines, numbers, quoted or
// bare strings, flow sequences of numbers) and the image it names.
#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <map>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "grey_image.hpp"
#include "robots/input_file.hpp"
#include "robots/map_world.hpp"

namespace robots {
namespace {

struct Entry {
  std::string value;
  int line = 0;
};

class YamlReader {
 public:
  explicit YamlReader(std::filesystem::path path) : path_(std::move(path)) {}

  // The message quotes the file's text: its control bytes (a lone CR, NULs) are written as
  // \xNN so that the error stays one printable line.
  [[noreturn]] void fail(int line, const std::string& what) const {
    std::string printable;
    for (const char c : what) {
      if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
        char escaped[5];
        std::snprintf(escaped, sizeof escaped, "\\x%02x", static_cast<unsigned char>(c));
        printable += escaped;
      } else {
        printable += c;
      }
    }
    throw std::runtime_error(path_.string() + (line > 0 ? ":" + std::to_string(line) : "") + ": " + printable);
  }

  std::map<std::string, Entry> read() const {
    std::string whole;
    try {
      whole = read_input_file(path_, kMaxTextInputBytes);
    } catch (const std::invalid_argument& e) {
      fail(0, std::string(e.what()) + " (expected a map_server YAML file)");
    }
    std::istringstream in(whole);
    std::map<std::string, Entry> entries;
    std::string text;
    for (int line = 1; std::getline(in, text); ++line) {
      const std::string content = trim(strip_comment(text));
      if (content.empty()) continue;
      const auto colon = content.find(':');
      if (colon == std::string::npos) fail(line, "expected 'key: value', got '" + content + "'");
      const std::string key = trim(content.substr(0, colon));
      if (!valid_key(key)) fail(line, "expected 'key: value' with a plain key, got '" + content + "'");
      if (entries.count(key)) fail(line, "duplicate key '" + key + "' (first on line " +
                                             std::to_string(entries[key].line) + ")");
      entries[key] = Entry{trim(content.substr(colon + 1)), line};
    }
    return entries;
  }

  double number(const Entry& e, const std::string& key) const {
    return parse_number(e.value, e.line, key);
  }

  std::vector<double> numbers(const Entry& e, const std::string& key, std::size_t count) const {
    const std::string& v = e.value;
    if (v.size() < 2 || v.front() != '[' || v.back() != ']') {
      fail(e.line, key + ": expected a list [" + std::to_string(count) + " numbers], got '" + v + "'");
    }
    std::vector<double> values;
    std::string_view rest(v.data() + 1, v.size() - 2);
    while (!trim(std::string(rest)).empty()) {
      const auto comma = rest.find(',');
      values.push_back(parse_number(trim(std::string(rest.substr(0, comma))), e.line, key));
      if (comma == std::string_view::npos) break;
      rest.remove_prefix(comma + 1);
    }
    if (values.size() != count) {
      fail(e.line, key + ": expected " + std::to_string(count) + " numbers, got " +
                       std::to_string(values.size()));
    }
    return values;
  }

  std::string string(const Entry& e, const std::string& key) const {
    std::string v = e.value;
    if (v.size() >= 2 && (v.front() == '"' || v.front() == '\'')) {
      if (v.back() != v.front()) fail(e.line, key + ": unterminated quoted string");
      v = v.substr(1, v.size() - 2);
    }
    if (v.empty()) fail(e.line, key + ": expected a file name");
    return v;
  }

 private:
  static std::string strip_comment(const std::string& line) {
    char quote = 0;
    for (std::size_t i = 0; i < line.size(); ++i) {
      const char c = line[i];
      if (quote) {
        if (c == quote) quote = 0;
      } else if (c == '"' || c == '\'') {
        quote = c;
      } else if (c == '#') {
        return line.substr(0, i);
      }
    }
    return line;
  }

  static std::string trim(const std::string& s) {
    const auto begin = s.find_first_not_of(" \t\r");
    if (begin == std::string::npos) return "";
    const auto end = s.find_last_not_of(" \t\r");
    return s.substr(begin, end - begin + 1);
  }

  static bool valid_key(const std::string& key) {
    if (key.empty()) return false;
    for (char c : key) {
      if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) return false;
    }
    return true;
  }

  double parse_number(const std::string& text, int line, const std::string& key) const {
    double value = 0.0;
    const char* begin = text.data();
    const char* end = text.data() + text.size();
    if (!text.empty() && *begin == '+') ++begin;
    const auto [ptr, ec] = std::from_chars(begin, end, value);
    if (text.empty() || ec != std::errc() || ptr != end || !std::isfinite(value)) {
      fail(line, key + ": expected a number, got '" + text + "'");
    }
    return value;
  }

  std::filesystem::path path_;
};

// The ground the map covers is bounded (kMaxMapAreaM2), and so is the box holding it and the
// world's origin: the world's ground-truth grid spans both.
void check_extent(const YamlReader& yaml, const OccupancyMap& map, int width, int height, int resolution_line,
                  int origin_line) {
  const double width_m = width * map.resolution, height_m = height * map.resolution;
  auto span = [](double w, double h) { return std::to_string(w) + " m x " + std::to_string(h) + " m"; };
  const std::string limit = std::to_string(static_cast<long>(kMaxMapAreaM2)) + " m2";
  if (!(width_m * height_m <= kMaxMapAreaM2)) {
    yaml.fail(resolution_line, "resolution: the map would span " + span(width_m, height_m) + ", more than " +
                                   limit + " (expected metres per pixel, e.g. 0.05)");
  }
  const double c = std::cos(map.origin.theta), s = std::sin(map.origin.theta);
  double xmin = 0.0, xmax = 0.0, ymin = 0.0, ymax = 0.0;
  const std::array<std::pair<double, double>, 4> corners{{{0.0, 0.0}, {width_m, 0.0}, {0.0, height_m}, {width_m, height_m}}};
  for (const auto& [lx, ly] : corners) {
    const double x = map.origin.x + c * lx - s * ly, y = map.origin.y + s * lx + c * ly;
    xmin = std::min(xmin, x);
    xmax = std::max(xmax, x);
    ymin = std::min(ymin, y);
    ymax = std::max(ymax, y);
  }
  if (!((xmax - xmin) * (ymax - ymin) <= kMaxMapAreaM2)) {
    yaml.fail(origin_line, "origin: the map and the world's origin (0, 0) span " +
                               span(xmax - xmin, ymax - ymin) + ", more than " + limit +
                               " (expected the map's lower-left corner within a few hundred metres of 0, 0)");
  }
}

}  // namespace

Pose2D OccupancyMap::pixel_center(int row, int col) const {
  const double lx = (col + 0.5) * resolution;
  const double ly = (height - row - 0.5) * resolution;
  const double c = std::cos(origin.theta), s = std::sin(origin.theta);
  return Pose2D{origin.x + c * lx - s * ly, origin.y + s * lx + c * ly, origin.theta};
}

OccupancyMap read_occupancy_map(const std::filesystem::path& yaml_path) {
  const YamlReader yaml(yaml_path);
  auto entries = yaml.read();

  static const char* const known[] = {"image", "resolution", "origin", "negate", "occupied_thresh",
                                      "free_thresh", "mode", "start_pose"};
  for (const auto& entry : entries) {
    const std::string& key = entry.first;
    if (std::find_if(std::begin(known), std::end(known), [&](const char* k) { return key == k; }) ==
        std::end(known)) {
      yaml.fail(entry.second.line, "unknown key '" + key + "' (expected image, resolution, origin, negate, "
                                                            "occupied_thresh, free_thresh, mode, start_pose)");
    }
  }
  auto required = [&](const char* key) -> const Entry& {
    const auto it = entries.find(key);
    if (it == entries.end()) yaml.fail(0, std::string("missing required field '") + key + "'");
    return it->second;
  };

  OccupancyMap map;
  map.yaml_path = yaml_path;

  const Entry& resolution = required("resolution");
  map.resolution = yaml.number(resolution, "resolution");
  if (map.resolution <= 0.0) yaml.fail(resolution.line, "resolution: expected metres per pixel > 0");

  const Entry& origin = required("origin");
  const auto o = yaml.numbers(origin, "origin", 3);
  map.origin = Pose2D{o[0], o[1], o[2]};

  const Entry& negate = required("negate");
  const double n = yaml.number(negate, "negate");
  if (n != 0.0 && n != 1.0) yaml.fail(negate.line, "negate: expected 0 or 1");
  map.negate = n == 1.0;

  const Entry& occupied = required("occupied_thresh");
  const Entry& free = required("free_thresh");
  map.occupied_thresh = yaml.number(occupied, "occupied_thresh");
  map.free_thresh = yaml.number(free, "free_thresh");
  if (map.occupied_thresh < 0.0 || map.occupied_thresh > 1.0) {
    yaml.fail(occupied.line, "occupied_thresh: expected a probability in [0, 1]");
  }
  if (map.free_thresh < 0.0 || map.free_thresh > map.occupied_thresh) {
    yaml.fail(free.line, "free_thresh: expected a probability in [0, occupied_thresh]");
  }

  if (const auto mode = entries.find("mode"); mode != entries.end()) {
    const std::string m = yaml.string(mode->second, "mode");
    if (m != "trinary" && m != "scale") {
      yaml.fail(mode->second.line, "mode: expected trinary or scale (raw maps are not supported), got '" + m + "'");
    }
  }

  if (const auto start = entries.find("start_pose"); start != entries.end()) {
    const auto s = yaml.numbers(start->second, "start_pose", 3);
    map.start_pose = Pose2D{s[0], s[1], s[2]};
    map.start_pose_line = start->second.line;
  }

  // the image, relative to the YAML's folder
  const Entry& image = required("image");
  std::filesystem::path image_path = yaml.string(image, "image");
  if (image_path.is_relative()) image_path = yaml_path.parent_path() / image_path;
  map.image_path = image_path;
  std::error_code missing;
  if (!std::filesystem::exists(image_path, missing)) {
    yaml.fail(image.line, "image '" + image_path.string() + "' not found");
  }
  detail::GreyImage pixels;
  try {
    pixels = detail::read_grey_image(image_path, kMaxMapPixels, kMaxMapImageBytes);
  } catch (const std::runtime_error& e) {
    yaml.fail(image.line, "cannot read image '" + image_path.string() + "': " + e.what());
  }
  check_extent(yaml, map, pixels.width, pixels.height, resolution.line, origin.line);

  map.width = pixels.width;
  map.height = pixels.height;
  map.cells.resize(pixels.levels.size());
  for (std::size_t i = 0; i < pixels.levels.size(); ++i) {
    const double level = pixels.levels[i];
    const double p = map.negate ? level / 255.0 : (255.0 - level) / 255.0;
    map.cells[i] = p > map.occupied_thresh ? MapCell::occupied
                                           : (p < map.free_thresh ? MapCell::free : MapCell::unknown);
  }
  return map;
}

}  // namespace robots

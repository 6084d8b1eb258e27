#pragma once
// Colours of the robot's map, shared by the video's map inset and map.png.
#include <cstdint>

namespace render {

struct Rgb {
  std::uint8_t r = 0;
  std::uint8_t g = 0;
  std::uint8_t b = 0;
  friend bool operator==(const Rgb&, const Rgb&) = default;
};

struct MapStyle {
  Rgb unknown{150, 160, 175};
  Rgb free{255, 255, 255};      // occupancy 0; cells shade linearly to `occupied` at 100
  Rgb occupied{25, 25, 25};
  Rgb path{30, 110, 250};
  Rgb robot{220, 30, 30};
  Rgb attention{255, 140, 0};   // the contextual J-index arrow
  Rgb novelty{200, 0, 200};
  Rgb target{0, 160, 60};       // the current behavior's target
  int path_thickness_px = 2;
};

}  // namespace render

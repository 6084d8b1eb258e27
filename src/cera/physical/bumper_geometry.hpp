#pragma once
// Equation 3 of the paper: a panel's j-referent j = (BR cos BA, BR sin BA); its left and right
// j-referents are at BA + half_width and BA - half_width, same radius. "Left" is the
// counter-clockwise edge, i.e. the left as seen from the robot's centre looking towards the
// contact; for the rear array that is the robot's right-hand side.
#include <cmath>
#include <set>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "cera/geometry.hpp"
#include "cera/sensory_motor_services.hpp"
#include "physical/physical_support.hpp"

namespace cera::physical {

namespace detail {
inline std::string known_indexes(std::span<const BumperPanel> panels) {
  std::string s;
  for (const BumperPanel& p : panels) s += (s.empty() ? "" : ", ") + std::to_string(p.index);
  return s.empty() ? "none" : s;
}
}  // namespace detail

inline Vec2 panel_referent(double radius, double angle) { return radius * unit(angle); }
inline double left_edge(const BumperPanel& p) { return wrap_angle(p.angle + p.half_width); }
inline double right_edge(const BumperPanel& p) { return wrap_angle(p.angle - p.half_width); }

// Checks a panel list (finite angles, radius > 0, half width >= 0, unique indexes); throws
// std::invalid_argument naming `processor` otherwise.
inline void check_panels(std::string_view processor, std::span<const BumperPanel> panels) {
  std::set<int> seen;
  for (const BumperPanel& p : panels) {
    const std::string which = "bumper panel " + std::to_string(p.index);
    if (!std::isfinite(p.angle)) bad_input(processor, which + " has a non-finite angle");
    if (!(p.radius > 0.0 && std::isfinite(p.radius))) {
      bad_input(processor, which + " has radius " + std::to_string(p.radius) + "; expected > 0");
    }
    if (!(p.half_width >= 0.0 && p.half_width < kPi)) {
      bad_input(processor, which + " has half width " + std::to_string(p.half_width) +
                               "; expected a value in [0, pi)");
    }
    if (!seen.insert(p.index).second) bad_input(processor, which + " is listed twice");
  }
}

// The position in `panels` of the panel with BumperPanel::index == index; throws
// std::invalid_argument naming `processor`, the offending item (`source`) and the expected
// indexes when there is none.
inline std::size_t panel_slot(std::string_view processor, std::span<const BumperPanel> panels,
                              int index, const std::string& source) {
  for (std::size_t i = 0; i < panels.size(); ++i) {
    if (panels[i].index == index) return i;
  }
  bad_input(processor, source + " names bumper panel " + std::to_string(index) +
                           "; expected one of the bumper service's panels (" +
                           detail::known_indexes(panels) + ")");
}

}  // namespace cera::physical

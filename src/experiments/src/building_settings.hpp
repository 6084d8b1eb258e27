#pragma once
// The generated building's settings (robots::BuildingSpec), once for both places that read
// them: the scenario paths world.generate.<attribute> and the flags of `cera world generate`.
#include <string>
#include <string_view>
#include <vector>

#include "robots/building_generator.hpp"

namespace experiments::detail {

struct BuildingSetting {
  std::string attribute;  // "width_m": the path world.generate.width_m
  std::string flag;       // "--width-m"
  // Reads the value from text; throws std::invalid_argument saying what was expected.
  void (*set)(robots::BuildingSpec&, std::string_view text);
  std::string (*get)(const robots::BuildingSpec&);
};

const std::vector<BuildingSetting>& building_settings();  // width_m, height_m, seed, speckle

}  // namespace experiments::detail

#include "building_settings.hpp"

#include "scenario_values.hpp"

namespace experiments::detail {

const std::vector<BuildingSetting>& building_settings() {
  using robots::BuildingSpec;
  static const NumberRange side = NumberRange::closed(robots::kBuildingMinSideM, robots::kBuildingMaxSideM);
  static const std::vector<BuildingSetting> table = {
      {"width_m", "--width-m", [](BuildingSpec& b, std::string_view t) { b.width_m = parse_number(t, side); },
       [](const BuildingSpec& b) { return format_number(b.width_m); }},
      {"height_m", "--height-m", [](BuildingSpec& b, std::string_view t) { b.height_m = parse_number(t, side); },
       [](const BuildingSpec& b) { return format_number(b.height_m); }},
      {"seed", "--seed", [](BuildingSpec& b, std::string_view t) { b.seed = parse_unsigned(t); },
       [](const BuildingSpec& b) { return std::to_string(b.seed); }},
      {"speckle", "--speckle",
       [](BuildingSpec& b, std::string_view t) { b.speckle = parse_number(t, NumberRange::closed(0, 1)); },
       [](const BuildingSpec& b) { return format_number(b.speckle); }},
  };
  return table;
}

}  // namespace experiments::detail

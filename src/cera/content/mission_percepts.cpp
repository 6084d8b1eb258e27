#include "cera/mission_percepts.hpp"

#include "content/json_fields.hpp"

namespace cera {

using detail::write_pose;
using detail::write_vec;

void NearestObstacle::describe(cranium::JsonWriter& out) const {
  write_vec(out, "point", point);
  out.field("distance", distance_m).field("bearing", bearing);
}

void PossibleImpact::describe(cranium::JsonWriter& out) const {
  write_vec(out, "point", point);
  out.field("distance", distance_m).field("time_to_impact", time_to_impact_s).field("approaching", approaching);
}

void MapPercept::describe(cranium::JsonWriter& out) const {
  write_pose(out, "robot", robot);
  out.field("known_free", known_free_m2);
  if (grid) out.field("width", grid->width()).field("height", grid->height()).field("resolution", grid->resolution());
}

void WallPercept::describe(cranium::JsonWriter& out) const {
  write_vec(out, "a", a);
  write_vec(out, "b", b);
  out.field("support", support);
}

void CorridorPercept::describe(cranium::JsonWriter& out) const {
  write_vec(out, "axis_a", axis_a);
  write_vec(out, "axis_b", axis_b);
  out.field("width", width_m);
}

void NoveltyPercept::describe(cranium::JsonWriter& out) const {
  write_vec(out, "target", target);
  out.field("bearing", bearing).field("path_distance", path_distance_m).field("unknown_cells", unknown_cells);
}

}  // namespace cera

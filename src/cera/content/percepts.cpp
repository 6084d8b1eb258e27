#include "cera/percepts.hpp"

#include "content/json_fields.hpp"

namespace cera {

using detail::write_pose;
using detail::write_vec;

void RawSonarEcho::describe(cranium::JsonWriter& out) const {
  out.field("transducer", transducer).field("range", range_m).field("time", time_ms).field("scan", scan);
}

void RawBumperContact::describe(cranium::JsonWriter& out) const {
  out.field("panel", panel).field("pressed", pressed).field("time", time_ms);
}

void RawOdometry::describe(cranium::JsonWriter& out) const {
  write_pose(out, "pose", pose);
  out.field("v", v).field("w", w).field("time", time_ms);
}

void BodyState::describe(cranium::JsonWriter& out) const {
  write_pose(out, "pose", pose);
  out.field("v", v).field("w", w).field("time", time_ms);
}

void SonarSinglePercept::describe(cranium::JsonWriter& out) const {
  out.field("transducer", transducer).field("range", range_m).field("echo", echo).field("scan", scan);
  write_pose(out, "from", sensed_from);
}

void BumperSinglePercept::describe(cranium::JsonWriter& out) const {
  out.field("panel", panel).field("front", front).field("pressed", pressed).field("angle", angle);
}

void BumperComplexPercept::describe(cranium::JsonWriter& out) const {
  out.key("panels").begin_array();
  for (int p : panels) out.value(p);
  out.end_array();
  out.field("front", front).field("left_angle", left_angle).field("right_angle", right_angle);
}

void SonarScanPercept::describe(cranium::JsonWriter& out) const {
  out.field("scan", scan);
  out.key("ranges").begin_array();
  for (const Reading& r : readings) out.value(r.range_m);
  out.end_array();
  write_pose(out, "from", sensed_from);
}

void ObstacleComplexPercept::describe(cranium::JsonWriter& out) const {
  out.field("nearest", nearest_m);
  out.key("transducers").begin_array();
  for (int t : transducers) out.value(t);
  out.end_array();
}

void MismatchPercept::describe(cranium::JsonWriter& out) const {
  out.field("transducer", transducer).field("predicted", predicted_m).field("measured", measured_m);
}

}  // namespace cera

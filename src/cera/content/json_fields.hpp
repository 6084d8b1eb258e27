#pragma once
// Small helpers for writing CERA values into trace lines.
#include <string_view>

#include "cera/geometry.hpp"
#include "cranium/json_writer.hpp"

namespace cera::detail {

inline void write_vec(cranium::JsonWriter& out, std::string_view key, const Vec2& v) {
  out.key(key).begin_array().value(v.x()).value(v.y()).end_array();
}

inline void write_pose(cranium::JsonWriter& out, std::string_view key, const Pose2& p) {
  out.key(key).begin_array().value(p.x).value(p.y).value(p.theta).end_array();
}

}  // namespace cera::detail

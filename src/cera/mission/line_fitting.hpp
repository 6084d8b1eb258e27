#pragma once
// Deterministic line fitting for sonar echo points: a Hough vote proposes lines (no random
// sampling), total least squares refines them, and gaps along a line split it into segments.
#include <cstdint>
#include <span>
#include <vector>

#include "cera/geometry.hpp"
#include "cranium/item.hpp"

namespace cera::mission {

struct EchoPoint {
  Vec2 position{0, 0};
  cranium::ItemId source = 0;  // the percept it came from
};

struct LineFitParams {
  int min_support = 6;             // distinct positions (at inlier_distance_m spacing) on a segment
  double min_length_m = 0.8;
  double inlier_distance_m = 0.06;
  double max_gap_m = 0.3;          // a longer gap between inliers splits the segment (doorways)
};

struct FittedSegment {
  Vec2 a{0, 0};
  Vec2 b{0, 0};
  int support = 0;
  std::vector<cranium::ItemId> sources;  // ascending
};

// Segments in the order they were found (strongest line first). `origin` only centres the
// Hough parameter space (use the robot's position); results do not otherwise depend on it.
std::vector<FittedSegment> fit_segments(std::span<const EchoPoint> points, const LineFitParams& params,
                                        const Vec2& origin);

// A line through `point` along unit `direction`, from total least squares.
struct Line {
  Vec2 point{0, 0};
  Vec2 direction{1, 0};
  Vec2 normal() const { return {-direction.y(), direction.x()}; }
  double distance(const Vec2& p) const { return std::abs(normal().dot(p - point)); }
};
Line fit_line(std::span<const Vec2> points);

}  // namespace cera::mission

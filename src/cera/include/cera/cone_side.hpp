#pragma once
// Which side of a cone's edge a direction lies, without its angle when that is sure.
#include <cmath>

namespace cera {

enum class ConeSide { inside, outside, edge };

// A direction's components along and across a cone's axis (its length `length`) against the
// cone's half angle, by that angle's sine and cosine (a half angle in (0, pi/2)): the sign of
// length sin(half - |off axis|). Inside or outside only when the direction is more than 1e-9 rad
// from the edge, where |atan2(across, along)| > half answers the same (its error is some 1e-16
// rad); edge otherwise: ask the angle.
inline ConeSide cone_side(double along, double across, double length, double sin_half, double cos_half) {
  constexpr double kEdge = 1e-9;
  const double margin = along * sin_half - std::abs(across) * cos_half;
  if (margin > kEdge * length) return ConeSide::inside;
  if (margin < -kEdge * length) return ConeSide::outside;
  return ConeSide::edge;
}

}  // namespace cera

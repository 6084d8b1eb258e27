#pragma once
// A pose in the floor plane: metres and radians, theta counter-clockwise from the world x axis.

namespace robots {

struct Pose2D {
  double x = 0.0;
  double y = 0.0;
  double theta = 0.0;
};

}  // namespace robots

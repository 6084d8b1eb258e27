#pragma once
// What a wall or obstacle geom covers on the floor: a convex polygon (boxes, and anything
// tilted, by its bounding box) or a circle (spheres, upright cylinders and capsules; meshes by
// their bounding sphere), with its vertical extent. Shared by the ground-truth grid and the
// start-pose check.
#include <array>
#include <vector>

#include <mujoco/mjdata.h>
#include <mujoco/mjmodel.h>

namespace robots::detail {

struct Footprint {
  int geom = -1;
  bool circle = false;
  double cx = 0.0, cy = 0.0, radius = 0.0;       // circle
  std::vector<std::array<double, 2>> polygon;    // convex, counter-clockwise
  double xmin = 0.0, xmax = 0.0, ymin = 0.0, ymax = 0.0;
  double zmin = 0.0, zmax = 0.0;
};

// The footprints of group-1 geoms (planes excepted) whose vertical extent meets [zlow, zhigh].
std::vector<Footprint> wall_footprints(const mjModel* model, const mjData* data, double zlow,
                                       double zhigh);

// Whether the footprint and the rectangle [x0, x1] x [y0, y1] share a positive area.
bool overlaps_rectangle(const Footprint& f, double x0, double y0, double x1, double y1);

// Distance from (x, y) to the footprint; 0 inside.
double distance_to(const Footprint& f, double x, double y);

// The robot's height band: what a geom must reach into to block the robot.
inline constexpr double blocking_zlow = 0.02;
inline constexpr double blocking_zhigh = 0.25;

}  // namespace robots::detail

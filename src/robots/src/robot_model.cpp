#include "robot_model.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <stdexcept>

#include <mujoco/mujoco.h>

#include "mujoco_ptr.hpp"

namespace robots::detail {
namespace {

// The panels' directions (paper section 3.1); the rear array mirrors the front one.
constexpr std::array<double, 5> front_panel_angles_deg = {-52.0, -19.0, 0.0, 19.0, 52.0};

class Finder {
 public:
  Finder(const mjModel* m, const std::string& world) : m_(m), world_(world) {}

  int id(mjtObj type, const std::string& name, const char* what) const {
    const int found = mj_name2id(m_, type, name.c_str());
    if (found < 0) fail("the robot has no " + std::string(what) + " '" + name + "'");
    return found;
  }

  int sensor_of(mjtSensor type, int object, const std::string& about) const {
    for (int s = 0; s < m_->nsensor; ++s) {
      if (m_->sensor_type[s] == type && m_->sensor_objid[s] == object) return m_->sensor_adr[s];
    }
    fail("no " + std::string(type == mjSENS_TOUCH ? "touch" : "jointpos") + " sensor on '" +
         about + "'");
  }

  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error(world_ + ": " + what + " (see models/mjcf/pioneer3dx.xml)");
  }

 private:
  const mjModel* m_;
  const std::string& world_;
};

double wrap_angle(double a) {
  a = std::remainder(a, 2.0 * std::numbers::pi);
  return a <= -std::numbers::pi ? a + 2.0 * std::numbers::pi : a;
}

// Express a world point in the root body's frame.
void to_body_frame(const mjData* d, int body, const mjtNum* world, mjtNum* local) {
  mjtNum dif[3];
  mju_sub3(dif, world, d->xpos + 3 * body);
  mju_mulMatTVec(local, d->xmat + 9 * body, dif, 3, 3);
}

// The geom's box corners (its local bounding box) in the root body's frame.
std::array<std::array<mjtNum, 3>, 8> geom_corners_in_body(const mjModel* m, const mjData* d,
                                                          int geom, int body) {
  const mjtNum* size = m->geom_size + 3 * geom;
  mjtNum half[3] = {size[0], size[1], size[2]};
  switch (m->geom_type[geom]) {
    case mjGEOM_SPHERE: half[1] = half[2] = size[0]; break;
    case mjGEOM_CYLINDER: half[2] = size[1]; half[1] = size[0]; break;
    case mjGEOM_CAPSULE: half[2] = size[1] + size[0]; half[1] = size[0]; break;
    default: break;
  }
  std::array<std::array<mjtNum, 3>, 8> corners{};
  for (int c = 0; c < 8; ++c) {
    const mjtNum local[3] = {(c & 1 ? 1 : -1) * half[0], (c & 2 ? 1 : -1) * half[1],
                             (c & 4 ? 1 : -1) * half[2]};
    mjtNum world[3];
    mju_mulMatVec(world, d->geom_xmat + 9 * geom, local, 3, 3);
    mju_addTo3(world, d->geom_xpos + 3 * geom);
    to_body_frame(d, body, world, corners[c].data());
  }
  return corners;
}

bool touches_walls(const mjModel* m, int geom) {
  return (m->geom_contype[geom] & wall_collision_bits) ||
         (m->geom_conaffinity[geom] & wall_collision_bits);
}

cera::BumperPanel panel_from_geometry(const mjModel* m, const mjData* d, int body, int index,
                                      int site, int panel_geom) {
  cera::BumperPanel panel;
  panel.index = index;
  panel.front = index < 5;
  const double nominal = front_panel_angles_deg[index % 5] + (panel.front ? 0.0 : 180.0);
  panel.angle = wrap_angle(nominal * std::numbers::pi / 180.0);

  // the contact surface: the outer face of the panel geom (or of the site if it has none)
  const bool has_geom = panel_geom >= 0;
  const mjtNum* xpos = has_geom ? d->geom_xpos + 3 * panel_geom : d->site_xpos + 3 * site;
  const mjtNum* xmat = has_geom ? d->geom_xmat + 9 * panel_geom : d->site_xmat + 9 * site;
  const mjtNum* size = has_geom ? m->geom_size + 3 * panel_geom : m->site_size + 3 * site;
  mjtNum center[3], normal_world[3] = {xmat[0], xmat[3], xmat[6]},
                    tangent_world[3] = {xmat[1], xmat[4], xmat[7]};
  to_body_frame(d, body, xpos, center);
  mjtNum normal[3], tangent[3];
  mju_mulMatTVec(normal, d->xmat + 9 * body, normal_world, 3, 3);
  mju_mulMatTVec(tangent, d->xmat + 9 * body, tangent_world, 3, 3);
  if (normal[0] * center[0] + normal[1] * center[1] < 0) mju_scl3(normal, normal, -1.0);
  const double face_x = center[0] + normal[0] * size[0];
  const double face_y = center[1] + normal[1] * size[0];
  panel.radius = std::hypot(face_x, face_y);
  // the panel's ends, as seen from the origin; the arcs to the nominal angle need not be equal
  // (the panels tile the bumper without gaps), so the j-referents use the shorter one and stay
  // on the panel
  const double end1 = wrap_angle(std::atan2(face_y + tangent[1] * size[1], face_x + tangent[0] * size[1]) - panel.angle);
  const double end2 = wrap_angle(std::atan2(face_y - tangent[1] * size[1], face_x - tangent[0] * size[1]) - panel.angle);
  panel.half_width = std::min(std::abs(end1), std::abs(end2));
  return panel;
}

}  // namespace

RobotModel find_robot(const mjModel* m, const std::string& world_name) {
  const Finder find(m, world_name);
  RobotModel robot;

  robot.root_body = find.id(mjOBJ_BODY, "pioneer", "body");
  const int root_joint = find.id(mjOBJ_JOINT, "pioneer_root", "joint");
  if (m->jnt_type[root_joint] != mjJNT_FREE || m->jnt_bodyid[root_joint] != robot.root_body) {
    find.fail("'pioneer_root' must be the free joint of body 'pioneer'");
  }
  robot.root_qpos = m->jnt_qposadr[root_joint];
  robot.root_qvel = m->jnt_dofadr[root_joint];

  robot.left_wheel_joint = find.id(mjOBJ_JOINT, "left_wheel", "joint");
  robot.right_wheel_joint = find.id(mjOBJ_JOINT, "right_wheel", "joint");
  robot.left_motor = find.id(mjOBJ_ACTUATOR, "left_wheel_motor", "actuator");
  robot.right_motor = find.id(mjOBJ_ACTUATOR, "right_wheel_motor", "actuator");
  for (auto [motor, joint] : {std::pair{robot.left_motor, robot.left_wheel_joint},
                              std::pair{robot.right_motor, robot.right_wheel_joint}}) {
    if (m->actuator_trntype[motor] != mjTRN_JOINT || m->actuator_trnid[2 * motor] != joint) {
      find.fail(std::string("actuator '") + mj_id2name(m, mjOBJ_ACTUATOR, motor) +
                "' must drive its wheel joint");
    }
  }
  robot.left_encoder = find.sensor_of(mjSENS_JOINTPOS, robot.left_wheel_joint, "left_wheel");
  robot.right_encoder = find.sensor_of(mjSENS_JOINTPOS, robot.right_wheel_joint, "right_wheel");

  // wheel size and track from the wheel bodies
  const int left_body = m->jnt_bodyid[robot.left_wheel_joint];
  const int right_body = m->jnt_bodyid[robot.right_wheel_joint];
  for (int g = 0; g < m->ngeom; ++g) {
    const int b = m->geom_bodyid[g];
    if ((b == left_body || b == right_body) &&
        (m->geom_type[g] == mjGEOM_CYLINDER || m->geom_type[g] == mjGEOM_SPHERE)) {
      robot.wheel_radius = std::max(robot.wheel_radius, static_cast<double>(m->geom_size[3 * g]));
    }
  }
  if (robot.wheel_radius <= 0.0) find.fail("the wheels have no cylinder or sphere geom");
  robot.track = std::abs(m->body_pos[3 * left_body + 1] - m->body_pos[3 * right_body + 1]);
  if (robot.track <= 0.0) find.fail("the wheels must be apart along the robot's y axis");

  robot.max_wheel_speed = std::numeric_limits<double>::infinity();
  for (int motor : {robot.left_motor, robot.right_motor}) {
    if (m->actuator_ctrllimited[motor]) {
      const mjtNum* range = m->actuator_ctrlrange + 2 * motor;
      robot.max_wheel_speed = std::min({robot.max_wheel_speed, std::abs(static_cast<double>(range[0])),
                                        std::abs(static_cast<double>(range[1]))});
    }
  }

  // positions at the model's reference configuration
  DataPtr data(mj_makeData(m));
  mj_kinematics(m, data.get());
  const mjData* d = data.get();

  for (int i = 0; i < sonar_count; ++i) {
    SonarMount& sonar = robot.sonars[i];
    sonar.site = find.id(mjOBJ_SITE, "sonar" + std::to_string(i), "site");
    if (m->site_bodyid[sonar.site] != robot.root_body) find.fail("sonar sites must be on 'pioneer'");
    mjtNum local[3], axis_world[3] = {d->site_xmat[9 * sonar.site + 2], d->site_xmat[9 * sonar.site + 5],
                                      d->site_xmat[9 * sonar.site + 8]};
    to_body_frame(d, robot.root_body, d->site_xpos + 3 * sonar.site, local);
    mjtNum axis[3];
    mju_mulMatTVec(axis, d->xmat + 9 * robot.root_body, axis_world, 3, 3);
    sonar.x = local[0];
    sonar.y = local[1];
    sonar.heading = std::atan2(axis[1], axis[0]);
  }

  for (int i = 0; i < bumper_panel_count; ++i) {
    const std::string name = (i < 5 ? "bumper_front_" : "bumper_rear_") + std::to_string(i % 5);
    robot.bumper_sites[i] = find.id(mjOBJ_SITE, name, "site");
    if (m->site_bodyid[robot.bumper_sites[i]] != robot.root_body) {
      find.fail("bumper sites must be on 'pioneer'");
    }
    robot.bumper_touch[i] = find.sensor_of(mjSENS_TOUCH, robot.bumper_sites[i], name);
    const int panel_geom = mj_name2id(m, mjOBJ_GEOM, (name + "_panel").c_str());
    robot.panels[i] = panel_from_geometry(m, d, robot.root_body, i, robot.bumper_sites[i], panel_geom);
  }

  for (int g = 0; g < m->ngeom; ++g) {
    if (m->body_rootid[m->geom_bodyid[g]] != robot.root_body || !touches_walls(m, g)) continue;
    for (const auto& corner : geom_corners_in_body(m, d, g, robot.root_body)) {
      robot.footprint_radius = std::max(robot.footprint_radius, std::hypot(corner[0], corner[1]));
    }
  }

  for (int i = 0;; ++i) {
    const int body = mj_name2id(m, mjOBJ_BODY, ("obstacle" + std::to_string(i)).c_str());
    if (body < 0) break;
    if (m->body_mocapid[body] < 0) find.fail("obstacle" + std::to_string(i) + " must be a mocap body");
    robot.obstacle_body.push_back(body);
    robot.obstacle_mocap.push_back(m->body_mocapid[body]);
  }
  return robot;
}

}  // namespace robots::detail

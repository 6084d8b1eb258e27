#include "robots/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <limits>
#include <stdexcept>

#include <mujoco/mujoco.h>

#include "bumper_array.hpp"
#include "cranium/random.hpp"
#include "motor.hpp"
#include "mujoco_handlers.hpp"
#include "mujoco_ptr.hpp"
#include "noise_model.hpp"
#include "odometry.hpp"
#include "robot_model.hpp"
#include "robots/errors.hpp"
#include "sonar_array.hpp"
#include "wall_pool.hpp"

namespace robots {
namespace {

// The MuJoCo warnings that mean the state is no longer physical.
constexpr mjtWarning divergence_warnings[] = {mjWARN_BADQPOS, mjWARN_BADQVEL, mjWARN_BADQACC, mjWARN_BADCTRL};

const char* warning_name(int warning) {
  switch (warning) {
    case mjWARN_BADQPOS: return "mjWARN_BADQPOS (bad number in qpos)";
    case mjWARN_BADQVEL: return "mjWARN_BADQVEL (bad number in qvel)";
    case mjWARN_BADQACC: return "mjWARN_BADQACC (bad number in qacc)";
    case mjWARN_BADCTRL: return "mjWARN_BADCTRL (bad number in ctrl)";
    default: return "MuJoCo warning";
  }
}

void set_yaw(mjtNum* quat, double theta) {
  quat[0] = std::cos(theta / 2.0);
  quat[1] = 0.0;
  quat[2] = 0.0;
  quat[3] = std::sin(theta / 2.0);
}

// A Simulation of a floor plan steps its own copy of the physics model: its wall slots change.
detail::ModelPtr own_physics_model(const World& w) {
  if (!w.map_physics()) return nullptr;
  detail::ModelPtr copy(mj_copyModel(nullptr, w.physics_model()));
  if (!copy) throw std::runtime_error(w.name() + ": cannot copy the physics model");
  return copy;
}

// How high an obstacle body must stand for its geoms to rest on the floor.
double standing_height(const mjModel* m, int body) {
  double lowest = std::numeric_limits<double>::infinity();
  for (int g = m->body_geomadr[body]; g < m->body_geomadr[body] + m->body_geomnum[body]; ++g) {
    const double half = m->geom_type[g] == mjGEOM_BOX      ? m->geom_size[3 * g + 2]
                        : m->geom_type[g] == mjGEOM_CYLINDER ? m->geom_size[3 * g + 1]
                                                             : m->geom_rbound[g];
    lowest = std::min(lowest, m->geom_pos[3 * g + 2] - half);
  }
  return std::isfinite(lowest) ? -lowest : 0.0;
}

}  // namespace

struct Simulation::Impl {
  Impl(const World& w, Pose2D start_pose, RobotConfig robot_config, NoiseConfig noise_config,
       std::uint64_t episode_seed)
      : world(w),
        own_model(own_physics_model(w)),
        m(own_model ? own_model.get() : w.model()),
        window(w.map_physics() && w.map_physics()->world_body_window),
        robot(w.robot()),
        config(robot_config),
        noise(std::move(noise_config)),
        seed(episode_seed),
        sonar(window ? w.model() : m, robot, config.sonar,
              w.map_physics() && !window ? &w.map_physics()->walls : nullptr),
        sonar_noise(cranium::Random(episode_seed).stream("sonar_noise")),
        odometry_noise(cranium::Random(episode_seed).stream("odometry_noise")),
        bumpers(robot, config.bumper),
        odometry(robot.wheel_radius, robot.track),
        start(start_pose),
        dt(m->opt.timestep) {
    if (own_model) pool.emplace(own_model.get(), *w.map_physics(), w.model());
    if (window) {
      echo_data.reset(mj_makeData(w.model()));
      if (!echo_data) throw std::runtime_error(w.name() + ": cannot allocate mjData");
      mj_kinematics(w.model(), echo_data.get());  // the static geoms, where they stay
    }
  }

  const World& world;
  detail::ModelPtr own_model;    // floor plans: the physics model with this episode's wall slots
  const mjModel* m;              // what is stepped: own_model, or the world's model
  std::optional<detail::WallPool> pool;
  bool window;                   // an MJCF world's window: the sonar casts in the world's model
  detail::DataPtr echo_data;     // the world's model at this state, for the sonar (window only)
  const detail::RobotModel& robot;
  detail::DataPtr d;
  RobotConfig config;
  NoiseConfig noise;
  std::uint64_t seed;

  detail::SonarArray sonar;
  detail::SonarNoiseModel sonar_noise;
  detail::OdometryNoiseModel odometry_noise;
  detail::BumperArray bumpers;
  detail::OdometryIntegrator odometry;

  std::vector<double> true_ranges = std::vector<double>(sonar_count);
  std::vector<SonarCone> cones = std::vector<SonarCone>(sonar_count);
  cera::SonarScan scan;
  bool scanned = false;
  std::vector<cera::BumperContact> events;

  cera::MotorCommand command;
  WheelCommand wheels;

  Pose2D start;
  double dt;
  std::uint64_t steps = 0;
  bool sensed = false;           // between sense() and advance()
  bool encoders_started = false;
  double last_left = 0.0, last_right = 0.0;

  double push_fx = 0.0, push_fy = 0.0;
  TimeMs push_until_ms = 0;

  SimulationHealth health = SimulationHealth::running;
  std::string health_message;
  std::vector<std::string> warnings;

  TimeMs now() const { return static_cast<TimeMs>(std::llround(static_cast<double>(steps) * dt * 1000.0)); }

  void require_running(const char* what) const {
    if (health != SimulationHealth::running) {
      throw std::logic_error(std::string("Simulation::") + what + ": the simulation has ended (" +
                             health_message + ")");
    }
  }

  void mark(SimulationHealth h, const std::string& message) {
    health = h;
    char prefix[64];
    std::snprintf(prefix, sizeof prefix, "at t = %lld ms: ", static_cast<long long>(now()));
    health_message = prefix + message;
  }

  // Collects this thread's MuJoCo warnings; a divergence warning or a non-finite state ends it.
  void check_health() {
    const auto fresh = detail::take_thread_warnings();
    warnings.insert(warnings.end(), fresh.begin(), fresh.end());
    for (mjtWarning w : divergence_warnings) {
      if (d->warning[w].number > 0) {
        mark(SimulationHealth::diverged, std::string(warning_name(w)) +
                                             (fresh.empty() ? "" : ": " + fresh.back()));
        return;
      }
    }
    for (int i = 0; i < m->nq; ++i) {
      if (!std::isfinite(d->qpos[i])) return mark(SimulationHealth::diverged, "NaN or inf in qpos[" + std::to_string(i) + "]");
    }
    for (int i = 0; i < m->nv; ++i) {
      if (!std::isfinite(d->qvel[i])) return mark(SimulationHealth::diverged, "NaN or inf in qvel[" + std::to_string(i) + "]");
    }
  }

  // The walls near the robot's current position into the physics model, before a position stage.
  void place_walls() {
    if (!pool) return;
    const mjtNum* root = d->qpos + robot.root_qpos;
    pool->update(root[0], root[1]);
  }

  // The data the sonar casts in: the physics' own, or for a window the world's full model with
  // the physics' sites and geoms (as this step's kinematics placed them: computing them again
  // from qpos could differ in the last bit) but the static geoms where the world has them.
  const mjData* echo_state() {
    if (!window) return d.get();
    const mjModel* full = world.model();
    const detail::MapPhysics& physics = *world.map_physics();
    mjData* e = echo_data.get();
    std::copy_n(d->site_xpos, 3 * full->nsite, e->site_xpos);
    std::copy_n(d->site_xmat, 9 * full->nsite, e->site_xmat);
    const auto copy_geoms = [&](int begin, int end) {
      std::copy(d->geom_xpos + 3 * begin, d->geom_xpos + 3 * end, e->geom_xpos + 3 * begin);
      std::copy(d->geom_xmat + 9 * begin, d->geom_xmat + 9 * end, e->geom_xmat + 9 * begin);
    };
    copy_geoms(0, physics.first_slot);
    copy_geoms(physics.first_slot + physics.slots, full->ngeom);
    return e;
  }

  // Runs a MuJoCo stage; a MuJoCo error ends the simulation and propagates.
  template <typename Stage>
  void run_stage(Stage stage) {
    try {
      stage();
    } catch (const MujocoError& e) {
      mark(SimulationHealth::failed, e.what());
      throw;
    }
    check_health();
  }

  void read_encoders(TimeMs t) {
    const double left = d->sensordata[robot.left_encoder];
    const double right = d->sensordata[robot.right_encoder];
    if (!encoders_started) {
      encoders_started = true;
      odometry.start(t);
    } else {
      const auto [dl, dr] = odometry_noise.apply(left - last_left, right - last_right, noise.odometry);
      odometry.integrate(dl, dr, dt, t);
    }
    last_left = left;
    last_right = right;
  }

  void read_sonar(TimeMs t) {
    scanned = t % config.sonar.period_ms == 0;
    if (!scanned) return;
    scan.range_m.resize(sonar_count);
    if (config.sonar.enabled) {
      sonar.cast(echo_state(), true_ranges, cones);
      sonar_noise.apply(true_ranges, noise.sonar, config.sonar, scan.range_m);
    } else {
      std::fill(scan.range_m.begin(), scan.range_m.end(), std::numeric_limits<double>::infinity());
    }
    scan.time_ms = t;
    ++scan.sequence;
  }
};

Simulation::Simulation(const World& world, Pose2D start, RobotConfig robot, NoiseConfig noise,
                       std::uint64_t seed) {
  install_mujoco_handlers();
  validate(robot);
  validate(noise);
  world.check_start_pose(start);
  // sensor times are whole milliseconds: the step must be too, and the scan period a multiple of it
  const double step_ms = world.model()->opt.timestep * 1000.0;
  if (step_ms < 1.0 - 1e-9 || std::abs(step_ms - std::round(step_ms)) > 1e-9) {
    throw std::invalid_argument(world.name() + ": the timestep must be a whole number of milliseconds, not " +
                                std::to_string(step_ms) + " ms");
  }
  if (robot.sonar.period_ms % std::llround(step_ms) != 0) {
    throw std::invalid_argument("SonarConfig.period_ms must be a multiple of the timestep (" +
                                std::to_string(std::llround(step_ms)) + " ms), got " +
                                std::to_string(robot.sonar.period_ms));
  }
  impl_ = std::make_unique<Impl>(world, start, robot, std::move(noise), seed);
  Impl& s = *impl_;
  s.d.reset(mj_makeData(s.m));
  if (!s.d) throw std::runtime_error(world.name() + ": cannot allocate mjData");

  // the robot at rest at the start pose, upright, at the model's height
  mjtNum* root = s.d->qpos + s.robot.root_qpos;
  root[0] = start.x;
  root[1] = start.y;
  set_yaw(root + 3, start.theta);
  s.place_walls();
  s.run_stage([&] { mj_forward(s.m, s.d.get()); });
  if (s.health != SimulationHealth::running) throw std::runtime_error(world.name() + ": " + s.health_message);
}

Simulation::~Simulation() = default;

const World& Simulation::world() const noexcept { return impl_->world; }
const mjModel* Simulation::model() const noexcept { return impl_->m; }
const mjData* Simulation::data() const noexcept { return impl_->d.get(); }
mjData* Simulation::mutable_data() noexcept { return impl_->d.get(); }
const RobotConfig& Simulation::robot_config() const noexcept { return impl_->config; }
std::uint64_t Simulation::seed() const noexcept { return impl_->seed; }
TimeMs Simulation::time_ms() const noexcept { return impl_->now(); }
std::uint64_t Simulation::step_count() const noexcept { return impl_->steps; }
double Simulation::timestep() const noexcept { return impl_->dt; }
Pose2D Simulation::start_pose() const noexcept { return impl_->start; }

Pose2D Simulation::ground_truth_pose() const noexcept {
  const mjtNum* q = impl_->d->qpos + impl_->robot.root_qpos;
  const double yaw = std::atan2(2.0 * (q[3] * q[6] + q[4] * q[5]), 1.0 - 2.0 * (q[5] * q[5] + q[6] * q[6]));
  return Pose2D{q[0], q[1], yaw};
}

GroundTruthGrid Simulation::ground_truth_grid(double cell_size) const {
  // the world's full model (every wall) at the current state: the robot and the mocap
  // obstacles as placed (the two models share their joints and mocap bodies)
  const mjModel* full = impl_->world.model();
  const mjData* d = impl_->d.get();
  detail::DataPtr copy(mj_makeData(full));
  if (!copy) throw std::runtime_error(impl_->world.name() + ": cannot allocate mjData");
  std::copy_n(d->qpos, full->nq, copy->qpos);
  std::copy_n(d->mocap_pos, 3 * full->nmocap, copy->mocap_pos);
  std::copy_n(d->mocap_quat, 4 * full->nmocap, copy->mocap_quat);
  mj_kinematics(full, copy.get());
  return robots::ground_truth_grid(full, copy.get(), impl_->start, cell_size);
}

int Simulation::obstacle_count() const noexcept { return static_cast<int>(impl_->robot.obstacle_mocap.size()); }

void Simulation::place_obstacle(int index, Pose2D pose) {
  if (index < 0 || index >= obstacle_count()) {
    throw std::out_of_range("place_obstacle: no obstacle" + std::to_string(index) + " (the world has " +
                            std::to_string(obstacle_count()) + ")");
  }
  const int body = impl_->robot.obstacle_body[index];
  mjtNum* pos = impl_->d->mocap_pos + 3 * impl_->robot.obstacle_mocap[index];
  pos[0] = pose.x;
  pos[1] = pose.y;
  pos[2] = standing_height(impl_->m, body);
  set_yaw(impl_->d->mocap_quat + 4 * impl_->robot.obstacle_mocap[index], pose.theta);
}

void Simulation::park_obstacle(int index) {
  if (index < 0 || index >= obstacle_count()) {
    throw std::out_of_range("park_obstacle: no obstacle" + std::to_string(index));
  }
  const int body = impl_->robot.obstacle_body[index];
  const int mocap = impl_->robot.obstacle_mocap[index];
  mju_copy3(impl_->d->mocap_pos + 3 * mocap, impl_->m->body_pos + 3 * body);
  mju_copy4(impl_->d->mocap_quat + 4 * mocap, impl_->m->body_quat + 4 * body);
}

void Simulation::push(double fx, double fy, TimeMs duration_ms) {
  if (!std::isfinite(fx) || !std::isfinite(fy) || duration_ms < 0) {
    throw std::invalid_argument("push: the force must be finite and the duration >= 0");
  }
  impl_->push_fx = fx;
  impl_->push_fy = fy;
  impl_->push_until_ms = impl_->now() + duration_ms;
}

const NoiseConfig& Simulation::noise() const noexcept { return impl_->noise; }

void Simulation::set_noise(const NoiseConfig& noise) {
  validate(noise);
  impl_->noise = noise;
}

void Simulation::set_motor_command(const cera::MotorCommand& command) { impl_->command = command; }
const cera::MotorCommand& Simulation::motor_command() const noexcept { return impl_->command; }
const WheelCommand& Simulation::wheel_command() const noexcept { return impl_->wheels; }

void Simulation::sense() {
  Impl& s = *impl_;
  s.require_running("sense");
  if (s.sensed) throw std::logic_error("Simulation::sense: called twice without advance()");
  const TimeMs t = s.now();

  mjtNum* force = s.d->xfrc_applied + 6 * s.robot.root_body;
  const bool pushing = t < s.push_until_ms;
  force[0] = pushing ? s.push_fx : 0.0;
  force[1] = pushing ? s.push_fy : 0.0;

  s.place_walls();
  s.run_stage([&] { mj_step1(s.m, s.d.get()); });
  if (s.health != SimulationHealth::running) return;

  s.read_encoders(t);
  s.bumpers.update(s.d.get(), s.noise.bumper, t, s.events);
  s.read_sonar(t);
  s.sensed = true;
}

void Simulation::advance() {
  Impl& s = *impl_;
  s.require_running("advance");
  if (!s.sensed) throw std::logic_error("Simulation::advance: call sense() first");
  s.wheels = detail::wheel_command(s.command, s.config.motor, s.robot.wheel_radius, s.robot.track,
                                   s.robot.max_wheel_speed);
  s.d->ctrl[s.robot.left_motor] = s.wheels.left_rad_s;
  s.d->ctrl[s.robot.right_motor] = s.wheels.right_rad_s;
  s.sensed = false;
  ++s.steps;
  s.run_stage([&] { mj_step2(s.m, s.d.get()); });
}

void Simulation::step() {
  sense();
  if (impl_->health == SimulationHealth::running) advance();
}

std::span<const cera::SonarTransducer> Simulation::sonar_transducers() const noexcept {
  return impl_->sonar.transducers();
}
const cera::SonarScan& Simulation::sonar_scan() const noexcept { return impl_->scan; }
bool Simulation::sonar_scanned() const noexcept { return impl_->scanned; }
std::span<const SonarCone> Simulation::sonar_cones() const noexcept { return impl_->cones; }
std::span<const cera::BumperPanel> Simulation::bumper_panels() const noexcept { return impl_->robot.panels; }
const std::vector<bool>& Simulation::bumper_pressed() const noexcept { return impl_->bumpers.pressed(); }

std::vector<cera::BumperContact> Simulation::take_bumper_events() {
  std::vector<cera::BumperContact> taken;
  taken.swap(impl_->events);
  return taken;
}

const cera::Odometry& Simulation::odometry() const noexcept { return impl_->odometry.odometry(); }
SimulationHealth Simulation::health() const noexcept { return impl_->health; }
const std::string& Simulation::health_message() const noexcept { return impl_->health_message; }
const std::vector<std::string>& Simulation::warnings() const noexcept { return impl_->warnings; }

}  // namespace robots

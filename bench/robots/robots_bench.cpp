// robots_bench: how fast the simulated Pioneer runs, in simulated seconds per wall second.
//
//   robots_bench [--world FILE.xml] [--steps N] [--repeats R]
//
// In one run, on the same MJCF, R times each (medians reported):
//   testspeed     Debian's mujoco-testspeed (a subprocess; its "Realtime factor" line), which
//                 steps the model as it is: the robot parked at the origin, small control noise
//   mj_step       a bare mj_step loop in this process, the robot driving a circle
//   services      robots::Simulation::step(): physics plus sonar cones, bumpers, odometry and
//                 motor service, with noise models on, driving the same circle
//   no cones      the same with the sonar disabled (no rays cast)
//   loop (fast)   robots::PhysicsLoop in fast mode with a CERA cycle that reads every service
// and the share of a step the sonar cones take: 1 - services(no cones) / services.
// Each figure is given against wall time (the target) and against the CPU time of the thread
// (or child process) that did the work, which a shared machine disturbs less.
#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <sys/resource.h>
#include <time.h>

#include <mujoco/mujoco.h>

#include "robots/robots.hpp"

namespace {

using Clock = std::chrono::steady_clock;

struct Options {
  std::string world = std::string(CERA_SOURCE_DIR) + "/models/mjcf/worlds/office.xml";
  int steps = 20000;
  int repeats = 5;
};

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument(arg + " needs a value");
      return argv[++i];
    };
    if (arg == "--world") {
      o.world = value();
    } else if (arg == "--steps") {
      o.steps = std::stoi(value());
    } else if (arg == "--repeats") {
      o.repeats = std::stoi(value());
    } else {
      throw std::invalid_argument("unknown argument '" + arg + "' (expected --world, --steps, --repeats)");
    }
  }
  if (o.steps < 1 || o.repeats < 1) throw std::invalid_argument("--steps and --repeats must be >= 1");
  return o;
}

double median(std::vector<double> xs) {
  std::sort(xs.begin(), xs.end());
  const std::size_t n = xs.size();
  return n % 2 ? xs[n / 2] : (xs[n / 2 - 1] + xs[n / 2]) / 2.0;
}

// Simulated seconds per second: of wall time and of this thread's CPU time.
struct Factor {
  double wall = 0.0;
  double cpu = 0.0;
};

double thread_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

double children_cpu_seconds() {
  rusage usage{};
  getrusage(RUSAGE_CHILDREN, &usage);
  return static_cast<double>(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
}

// `simulated` seconds over the time `body` takes.
Factor timed(double simulated, const std::function<void()>& body) {
  const auto start = Clock::now();
  const double cpu_start = thread_cpu_seconds();
  body();
  const double cpu = thread_cpu_seconds() - cpu_start;
  const double wall = std::chrono::duration<double>(Clock::now() - start).count();
  return Factor{simulated / wall, simulated / cpu};
}

// mujoco-testspeed's own "Realtime factor" (wall), and its simulated seconds per CPU second of
// the whole child process (loading included); negative if it did not run.
Factor testspeed_factor(const Options& o, double timestep) {
  const std::string command = "mujoco-testspeed '" + o.world + "' " + std::to_string(o.steps) + " 1 0.01 2>&1";
  const double cpu_start = children_cpu_seconds();
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(command.c_str(), "r"), pclose);
  if (!pipe) return Factor{-1.0, -1.0};
  std::array<char, 512> line{};
  Factor factor{-1.0, -1.0};
  while (std::fgets(line.data(), line.size(), pipe.get())) {
    if (const char* at = std::strstr(line.data(), "Realtime factor")) {
      if (const char* colon = std::strchr(at, ':')) factor.wall = std::atof(colon + 1);
    }
  }
  pipe.reset();  // waits for the child
  if (factor.wall > 0) factor.cpu = o.steps * timestep / (children_cpu_seconds() - cpu_start);
  return factor;
}

cera::MotorCommand circle() {
  cera::MotorCommand command;
  command.v = 0.4;
  command.w = 0.8;  // a 0.5 m circle around the start, clear of the corridor walls
  return command;
}

robots::NoiseConfig bench_noise() {
  robots::NoiseConfig noise;
  noise.sonar.range_sd_m = 0.02;
  noise.sonar.dropout_probability = 0.02;
  noise.odometry.slip_sd_per_sqrt_rad = 0.01;
  return noise;
}

// Simulation::step() driving the circle.
Factor services_factor(const robots::World& world, const Options& o, bool cones) {
  robots::RobotConfig config;
  config.sonar.enabled = cones;
  robots::Simulation sim(world, world.default_start(), config, bench_noise(), 1);
  sim.set_motor_command(circle());
  const Factor factor = timed(o.steps * sim.timestep(), [&] {
    for (int i = 0; i < o.steps; ++i) sim.step();
  });
  if (sim.health() != robots::SimulationHealth::running) throw std::runtime_error(sim.health_message());
  return factor;
}

// The same motion with a bare mj_step loop.
Factor mj_step_factor(const robots::World& world, const Options& o) {
  const mjModel* m = world.model();
  std::unique_ptr<mjData, void (*)(mjData*)> d(mj_makeData(m), mj_deleteData);
  const robots::Pose2D start = world.default_start();
  const int root = m->jnt_qposadr[mj_name2id(m, mjOBJ_JOINT, "pioneer_root")];
  d->qpos[root] = start.x;
  d->qpos[root + 1] = start.y;
  const double v = circle().v, w = circle().w, r = 0.0975, half_track = 0.165;
  d->ctrl[mj_name2id(m, mjOBJ_ACTUATOR, "left_wheel_motor")] = (v - w * half_track) / r;
  d->ctrl[mj_name2id(m, mjOBJ_ACTUATOR, "right_wheel_motor")] = (v + w * half_track) / r;
  return timed(o.steps * m->opt.timestep, [&] {
    for (int i = 0; i < o.steps; ++i) mj_step(m, d.get());
  });
}

// PhysicsLoop in fast mode; CERA reads every service each cycle and commands the circle. Its
// CPU figure counts the caller's thread only (the CERA side), so only wall time is given.
double loop_factor(const robots::World& world, const Options& o) {
  robots::Simulation sim(world, world.default_start(), {}, bench_noise(), 1);
  const double duration = o.steps * sim.timestep();
  robots::PhysicsLoop loop(sim, robots::LoopConfig{robots::LoopMode::fast, 5, duration});
  auto services = loop.services();
  const robots::LoopResult result = loop.run([&](robots::TimeMs now) {
    (void)services.sonar.latest();
    (void)services.odometry.latest();
    (void)services.bumper.take_events();
    cera::MotorCommand command = circle();
    command.issued_ms = now;
    services.motor.command(command);
  });
  if (result.status != robots::LoopStatus::completed) throw std::runtime_error(result.message);
  return duration / result.wall_seconds;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const Options o = parse(argc, argv);
    robots::install_mujoco_handlers();
    const robots::World world = robots::World::from_mjcf(o.world);
    std::printf("robots_bench: %s, %d steps of %g s, %d repeats (medians; x = simulated s per wall s)\n",
                o.world.c_str(), o.steps, world.model()->opt.timestep, o.repeats);

    struct Series {
      std::vector<double> wall, cpu;
      void add(Factor f) {
        wall.push_back(f.wall);
        cpu.push_back(f.cpu);
      }
    };
    Series testspeed, bare, services, no_cones;
    std::vector<double> looped;
    const double dt = world.model()->opt.timestep;
    for (int r = 0; r < o.repeats; ++r) {
      testspeed.add(testspeed_factor(o, dt));
      bare.add(mj_step_factor(world, o));
      services.add(services_factor(world, o, true));
      no_cones.add(services_factor(world, o, false));
      looped.push_back(loop_factor(world, o));
    }
    std::printf("  %-38s %10s %10s %12s\n", "", "wall", "CPU", "us/step wall");
    auto row = [&](const char* name, double wall, double cpu) {
      std::printf("  %-38s %9.1fx %9.1fx %12.2f\n", name, wall, cpu, 1e6 * dt / wall);
    };
    if (median(testspeed.wall) > 0) {
      row("mujoco-testspeed (parked robot)", median(testspeed.wall), median(testspeed.cpu));
    } else {
      std::printf("  mujoco-testspeed: not found on PATH (Debian: libmujoco-samples)\n");
    }
    row("mj_step loop (driving)", median(bare.wall), median(bare.cpu));
    row("Simulation::step: services + cones", median(services.wall), median(services.cpu));
    row("Simulation::step: services, no cones", median(no_cones.wall), median(no_cones.cpu));
    std::printf("  %-38s %9.1fx %10s %12.2f\n", "PhysicsLoop fast, CERA beside", median(looped), "-",
                1e6 * dt / median(looped));
    const robots::SonarConfig sonar;
    std::printf("  sonar cones (8 x %d rays every %lld ms): %.1f %% of a step (wall), %.1f %% (CPU)\n",
                sonar.rays_per_cone, static_cast<long long>(sonar.period_ms),
                100.0 * (1.0 - median(services.wall) / median(no_cones.wall)),
                100.0 * (1.0 - median(services.cpu) / median(no_cones.cpu)));
    std::printf("  ratio services+cones / mj_step: %.2f (wall), %.2f (CPU)\n", median(services.wall) / median(bare.wall),
                median(services.cpu) / median(bare.cpu));
    if (median(testspeed.wall) > 0) {
      std::printf("  ratio services+cones / testspeed: %.2f (wall), %.2f (CPU)\n",
                  median(services.wall) / median(testspeed.wall), median(services.cpu) / median(testspeed.cpu));
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "robots_bench: %s\n", e.what());
    return 1;
  }
}

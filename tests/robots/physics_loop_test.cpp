// The physics loop: MuJoCo on its own thread (fast, realtime) or in line with CERA on the
// caller's (lockstep); the exchange, the modes, scheduled events, stopping, divergence and
// reflex latency.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <set>
#include <thread>

#include "robots_test_support.hpp"

namespace robots {
namespace {

using testing::world_file;

const World& office() {
  static const World world = World::from_mjcf(world_file("office"));
  return world;
}

// A simple reactive wanderer on the cera:: services: forward, turn away from near echoes,
// back off from bumps. Deterministic given what it reads.
struct Wanderer {
  cera::SensoryMotorServices services;
  void operator()(TimeMs now) {
    const cera::SonarScan scan = services.sonar.latest();
    double left = 10, right = 10;
    for (std::size_t i = 0; i < scan.range_m.size(); ++i) {
      (i < 4 ? left : right) = std::min(i < 4 ? left : right, scan.range_m[i]);
    }
    cera::MotorCommand command;
    command.issued_ms = now;
    const auto events = services.bumper.take_events();
    if (!events.empty()) {
      command.v = -0.2;
      command.stimulus_ms = events.front().time_ms;
    } else if (std::min(left, right) < 0.8) {
      command.v = 0.05;
      command.w = left < right ? -1.5 : 1.5;
    } else {
      command.v = 0.5;
      command.w = 0.2 * std::sin(now / 1000.0);
    }
    services.motor.command(command);
  }
};

NoiseConfig some_noise() {
  NoiseConfig noise;
  noise.sonar.range_sd_m = 0.02;
  noise.sonar.dropout_probability = 0.05;
  noise.odometry.slip_sd_per_sqrt_rad = 0.01;
  return noise;
}

// FNV-1a over the bits of every step's qpos and qvel.
std::uint64_t trajectory_hash(std::uint64_t seed, double seconds, LoopMode mode = LoopMode::lockstep) {
  Simulation sim(office(), office().default_start(), {}, some_noise(), seed);
  PhysicsLoop loop(sim, LoopConfig{mode, 5, seconds});
  std::uint64_t hash = 1469598103934665603ull;
  const mjModel* m = sim.model();
  loop.set_step_observer([&](const StepView&) {
    const mjData* d = sim.data();
    auto mix = [&](const mjtNum* values, int count) {
      for (int i = 0; i < count; ++i) {
        std::uint64_t bits;
        std::memcpy(&bits, &values[i], sizeof bits);
        hash = (hash ^ bits) * 1099511628211ull;
      }
    };
    mix(d->qpos, m->nq);
    mix(d->qvel, m->nv);
  });
  Wanderer wanderer{loop.services()};
  const LoopResult result = loop.run(wanderer);
  EXPECT_EQ(result.status, LoopStatus::completed) << result.message;
  return hash;
}

TEST(PhysicsLoop, LockstepRunsRepeatExactly) {
  const std::uint64_t first = trajectory_hash(17, 6.0);
  EXPECT_EQ(trajectory_hash(17, 6.0), first);
  EXPECT_NE(trajectory_hash(18, 6.0), first);  // the noise differs, and so does what CERA does
}

TEST(PhysicsLoop, LockstepGivesCeraOneCycleEveryStepsPerCycle) {
  Simulation sim(office(), office().default_start());
  PhysicsLoop loop(sim, LoopConfig{LoopMode::lockstep, 5, 1.0});
  auto services = loop.services();
  std::vector<TimeMs> times;
  bool frames_current = true;
  const LoopResult result = loop.run([&](TimeMs now) {
    times.push_back(now);
    // the frame is the one of this instant
    frames_current = frames_current && services.odometry.latest().time_ms == now;
  });
  EXPECT_EQ(result.status, LoopStatus::completed);
  EXPECT_EQ(result.steps, 500u);
  EXPECT_EQ(result.end_ms, 1000);
  EXPECT_EQ(result.cycles, 100u);
  ASSERT_EQ(times.size(), 100u);
  for (std::size_t i = 0; i < times.size(); ++i) EXPECT_EQ(times[i], static_cast<TimeMs>(10 * i));
  EXPECT_TRUE(frames_current);
}

// Lockstep hands nothing over between threads: the steps, the observer, the events and CERA's
// cycles all run on the caller's thread. Fast mode steps the physics on a thread of its own.
TEST(PhysicsLoop, LockstepRunsThePhysicsOnTheCallersThreadAndFastModeOnItsOwn) {
  for (LoopMode mode : {LoopMode::lockstep, LoopMode::fast}) {
    Simulation sim(office(), office().default_start());
    PhysicsLoop loop(sim, LoopConfig{mode, 5, 0.2});
    std::set<std::thread::id> physics, cera;
    loop.set_step_observer([&](const StepView&) { physics.insert(std::this_thread::get_id()); });
    loop.schedule(50, [&](Simulation&) { physics.insert(std::this_thread::get_id()); });
    const LoopResult result = loop.run([&](TimeMs) { cera.insert(std::this_thread::get_id()); });
    EXPECT_EQ(result.status, LoopStatus::completed);
    ASSERT_EQ(physics.size(), 1u);
    const std::set<std::thread::id> caller{std::this_thread::get_id()};
    if (mode == LoopMode::lockstep) {
      EXPECT_EQ(cera, caller);
      EXPECT_EQ(physics, caller);
    } else {
      // fast mode may end before CERA took a frame (it skips what it is too slow for)
      EXPECT_TRUE(cera.empty() || cera == caller);
      EXPECT_NE(physics, caller);
    }
  }
}

TEST(PhysicsLoop, ServicesAreViewsOfTheSensorFrame) {
  Simulation sim(office(), office().default_start());
  PhysicsLoop loop(sim, LoopConfig{LoopMode::lockstep, 5, 0.5});
  auto services = loop.services();
  EXPECT_EQ(services.sonar.transducers().size(), 8u);
  EXPECT_EQ(services.bumper.panels().size(), 10u);
  EXPECT_DOUBLE_EQ(services.motor.limits().max_speed, 1.2);
  cera::SonarScan last_scan;
  cera::Odometry last_odometry;
  loop.run([&](TimeMs now) {
    last_scan = services.sonar.latest();
    last_odometry = services.odometry.latest();
    EXPECT_EQ(services.bumper.pressed().size(), 10u);
    cera::MotorCommand command;
    command.v = 0.3;
    command.issued_ms = now;
    services.motor.command(command);
  });
  EXPECT_EQ(last_scan.time_ms, 480);  // scans every 40 ms; the last cycle is at 490
  EXPECT_EQ(last_scan.range_m.size(), 8u);
  EXPECT_GT(last_odometry.x, 0.05);    // the command moved the robot
  EXPECT_NEAR(last_odometry.x, sim.odometry().x, 0.01);
}

TEST(PhysicsLoop, ScheduledEventsRunAtTheirStepBeforeItsSensing) {
  Simulation sim(office(), office().default_start(), RobotConfig{}, NoiseConfig{});
  PhysicsLoop loop(sim, LoopConfig{LoopMode::lockstep, 5, 0.5});
  std::vector<std::pair<std::string, TimeMs>> ran;
  loop.schedule(101, [&](Simulation& s) { ran.emplace_back("b", s.time_ms()); });
  loop.schedule(101, [&](Simulation& s) { ran.emplace_back("c", s.time_ms()); });
  loop.schedule(40, [&](Simulation& s) { ran.emplace_back("a", s.time_ms()); });
  // kill the forward sonar at 200 ms: the scan of 200 ms already misses it
  loop.schedule(200, [](Simulation& s) {
    NoiseConfig noise = s.noise();
    noise.sonar.dead.push_back(3);
    s.set_noise(noise);
  });
  std::vector<std::pair<TimeMs, double>> forward;
  loop.set_step_observer([&](const StepView& view) {
    if (view.new_scan) forward.emplace_back(view.sonar.time_ms, view.sonar.range_m[3]);
  });
  loop.run([](TimeMs) {});
  ASSERT_EQ(ran.size(), 3u);
  EXPECT_EQ(ran[0], (std::pair<std::string, TimeMs>{"a", 40}));
  EXPECT_EQ(ran[1], (std::pair<std::string, TimeMs>{"b", 102}));  // the first step at or after 101 ms
  EXPECT_EQ(ran[2], (std::pair<std::string, TimeMs>{"c", 102}));
  ASSERT_EQ(forward.size(), 13u);  // 0, 40, ..., 480 ms
  for (auto [time, range] : forward) {
    if (time < 200) {
      EXPECT_LT(range, 5.0) << time;
    } else {
      EXPECT_EQ(range, INFINITY) << time;
    }
  }
}

TEST(PhysicsLoop, ReflexLatencyIsMeasuredWhenTheCommandIsFirstApplied) {
  Simulation sim(office(), office().default_start());
  PhysicsLoop loop(sim, LoopConfig{LoopMode::lockstep, 5, 0.2});
  auto services = loop.services();
  std::vector<ReflexLatency> observed;
  loop.set_step_observer([&](const StepView& view) {
    if (view.reflex) observed.push_back(*view.reflex);
  });
  const LoopResult result = loop.run([&](TimeMs now) {
    if (now == 50 || now == 120) {
      cera::MotorCommand command;
      command.v = 0.1;
      command.issued_ms = now;
      command.stimulus_ms = now - 7;
      services.motor.command(command);
    }
  });
  ASSERT_EQ(result.reflexes.size(), 2u);
  EXPECT_EQ(result.reflexes[0].stimulus_ms, 43);
  EXPECT_EQ(result.reflexes[0].issued_ms, 50);
  EXPECT_EQ(result.reflexes[0].applied_ms, 50);  // lockstep: applied in the step of the cycle
  EXPECT_EQ(result.reflexes[1].applied_ms, 120);
  ASSERT_EQ(observed.size(), 2u);
  EXPECT_EQ(observed[1].stimulus_ms, 113);
}

TEST(PhysicsLoop, BumpsReachCeraAsEventsInTimeOrder) {
  const World world = World::from_mjcf(world_file("empty_arena"));
  Simulation sim(world, Pose2D{2.2, 0.0, 0.0});
  PhysicsLoop loop(sim, LoopConfig{LoopMode::lockstep, 5, 3.0});
  auto services = loop.services();
  std::vector<cera::BumperContact> events;
  loop.run([&](TimeMs now) {
    cera::MotorCommand command;
    command.issued_ms = now;
    command.v = 0.3;
    for (const auto& e : services.bumper.take_events()) {
      events.push_back(e);
      if (e.pressed) command.stimulus_ms = e.time_ms;
    }
    if (command.stimulus_ms >= 0) command.v = -0.3;
    services.motor.command(command);
  });
  ASSERT_FALSE(events.empty());
  EXPECT_TRUE(events.front().pressed);
  EXPECT_GE(events.front().panel, 1);  // a centre front panel: -19, 0 or 19 degrees
  EXPECT_LE(events.front().panel, 3);
  for (std::size_t i = 1; i < events.size(); ++i) EXPECT_GE(events[i].time_ms, events[i - 1].time_ms);
}

TEST(PhysicsLoop, ReflexLatencyInLockstepIsUnderOneCycle) {
  const World world = World::from_mjcf(world_file("empty_arena"));
  Simulation sim(world, Pose2D{2.2, 0.0, 0.0});
  PhysicsLoop loop(sim, LoopConfig{LoopMode::lockstep, 5, 3.0});
  auto services = loop.services();
  const LoopResult result = loop.run([&](TimeMs now) {
    cera::MotorCommand command;
    command.issued_ms = now;
    command.v = 0.3;
    for (const auto& e : services.bumper.take_events()) {
      if (e.pressed && command.stimulus_ms < 0) command.stimulus_ms = e.time_ms;
    }
    if (command.stimulus_ms >= 0) command.v = -0.3;
    services.motor.command(command);
  });
  ASSERT_FALSE(result.reflexes.empty());
  for (const auto& r : result.reflexes) {
    EXPECT_GE(r.applied_ms - r.stimulus_ms, 0);
    EXPECT_LT(r.applied_ms - r.stimulus_ms, 10);
  }
}

TEST(PhysicsLoop, DivergenceEndsTheEpisodeWithTheDivergedStatus) {
  std::filesystem::remove("MUJOCO_LOG.TXT");
  Simulation sim(office(), office().default_start());
  PhysicsLoop loop(sim, LoopConfig{LoopMode::lockstep, 5, 5.0});
  loop.schedule(300, [](Simulation& s) { s.mutable_data()->qvel[2] = INFINITY; });
  const LoopResult result = loop.run([](TimeMs) {});
  EXPECT_EQ(result.status, LoopStatus::diverged);
  EXPECT_NE(result.message.find("mjWARN_BADQVEL"), std::string::npos) << result.message;
  EXPECT_EQ(result.end_ms, 300);
  EXPECT_FALSE(result.warnings.empty());
  EXPECT_STREQ(to_string(result.status), "diverged");
  EXPECT_FALSE(std::filesystem::exists("MUJOCO_LOG.TXT"));
}

TEST(PhysicsLoop, AThrowingEventEndsWithTheErrorStatus) {
  Simulation sim(office(), office().default_start());
  PhysicsLoop loop(sim, LoopConfig{LoopMode::fast, 5, 5.0});
  loop.schedule(100, [](Simulation&) { throw std::runtime_error("scripted failure"); });
  const LoopResult result = loop.run([](TimeMs) {});
  EXPECT_EQ(result.status, LoopStatus::error);
  EXPECT_EQ(result.message, "a scheduled event threw: scripted failure");
  EXPECT_EQ(result.end_ms, 100);
}

TEST(PhysicsLoop, ACeraExceptionStopsThePhysicsAndIsRethrown) {
  for (LoopMode mode : {LoopMode::lockstep, LoopMode::fast}) {
    Simulation sim(office(), office().default_start());
    PhysicsLoop loop(sim, LoopConfig{mode, 5, 30.0});
    EXPECT_THROW(loop.run([](TimeMs now) {
                   if (now >= 100) throw std::logic_error("controller bug");
                 }),
                 std::logic_error);
    EXPECT_LT(sim.time_ms(), 30000);
  }
}

TEST(PhysicsLoop, RequestStopEndsTheEpisode) {
  Simulation sim(office(), office().default_start());
  PhysicsLoop loop(sim, LoopConfig{LoopMode::lockstep, 5, 30.0});
  const LoopResult result = loop.run([&](TimeMs now) {
    if (now == 200) loop.request_stop();
  });
  EXPECT_EQ(result.status, LoopStatus::stopped);
  EXPECT_EQ(result.end_ms, 202);  // the step of that cycle finishes, then the loop stops
}

TEST(PhysicsLoop, RequestStopFromAnotherThreadStopsARealtimeRun) {
  Simulation sim(office(), office().default_start());
  PhysicsLoop loop(sim, LoopConfig{LoopMode::realtime, 5, 60.0});
  std::thread stopper([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(150));
    loop.request_stop();
  });
  const LoopResult result = loop.run([](TimeMs) {});
  stopper.join();
  EXPECT_EQ(result.status, LoopStatus::stopped);
  EXPECT_LT(result.end_ms, 10000);
}

TEST(PhysicsLoop, RealtimeModeIsPacedByTheWallClock) {
  Simulation sim(office(), office().default_start());
  PhysicsLoop loop(sim, LoopConfig{LoopMode::realtime, 5, 0.4});
  const auto start = std::chrono::steady_clock::now();
  const LoopResult result = loop.run([](TimeMs) {});
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(result.status, LoopStatus::completed);
  EXPECT_GT(wall, 0.3);  // not much faster than real time (unpaced, 0.4 s takes a few ms)
  EXPECT_GT(result.cycles, 0u);
}

TEST(PhysicsLoop, FastModeRunsCeraBesideThePhysics) {
  Simulation sim(office(), office().default_start(), {}, some_noise(), 3);
  PhysicsLoop loop(sim, LoopConfig{LoopMode::fast, 5, 3.0});
  Wanderer wanderer{loop.services()};
  std::atomic<int> steps_seen{0};
  loop.set_step_observer([&](const StepView& view) {
    steps_seen.fetch_add(1, std::memory_order_relaxed);
    EXPECT_EQ(view.qpos.size(), static_cast<std::size_t>(sim.model()->nq));
    EXPECT_EQ(view.sonar_cones.size(), 8u);
  });
  const LoopResult result = loop.run(wanderer);
  EXPECT_EQ(result.status, LoopStatus::completed);
  EXPECT_EQ(result.steps, 1500u);
  EXPECT_EQ(steps_seen.load(), 1500);
  EXPECT_GT(result.cycles, 0u);
  EXPECT_LE(result.cycles, 300u);  // at most one per offered frame
}

TEST(PhysicsLoop, ObserverSeesEveryStepInOrder) {
  Simulation sim(office(), office().default_start());
  PhysicsLoop loop(sim, LoopConfig{LoopMode::lockstep, 5, 0.2});
  std::vector<TimeMs> times;
  int scans = 0;
  loop.set_step_observer([&](const StepView& view) {
    times.push_back(view.time_ms);
    scans += view.new_scan;
    EXPECT_EQ(view.bumper_pressed.size(), 10u);
    EXPECT_NEAR(view.pose.x, sim.ground_truth_pose().x, 1e-12);
  });
  loop.run([](TimeMs) {});
  ASSERT_EQ(times.size(), 100u);
  for (std::size_t i = 0; i < times.size(); ++i) EXPECT_EQ(times[i], static_cast<TimeMs>(2 * (i + 1)));
  EXPECT_EQ(scans, 5);  // 0, 40, 80, 120, 160 ms
}

TEST(PhysicsLoop, ALoopRunsOnceAndRejectsBadConfigs) {
  Simulation sim(office(), office().default_start());
  EXPECT_THROW(PhysicsLoop(sim, LoopConfig{LoopMode::lockstep, 0, 1.0}), std::invalid_argument);
  EXPECT_THROW(PhysicsLoop(sim, LoopConfig{LoopMode::lockstep, 5, -1.0}), std::invalid_argument);
  PhysicsLoop loop(sim, LoopConfig{LoopMode::lockstep, 5, 0.01});
  loop.run([](TimeMs) {});
  EXPECT_THROW(loop.run([](TimeMs) {}), std::logic_error);
}

}  // namespace
}  // namespace robots

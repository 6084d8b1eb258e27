// The sensors' noise and fault models: each matches its parameters over many samples, the same
// seed repeats bit for bit, another seed differs, and the streams are independent.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include "robots_test_support.hpp"

namespace robots {
namespace {

using testing::drive;
using testing::no_echo;
using testing::world_file;


const World& arena() {
  static const World world = World::from_mjcf(world_file("empty_arena"));
  return world;
}

// A scan every step, the robot at rest in the arena's centre.
RobotConfig every_step_sonar() {
  RobotConfig config;
  config.sonar.period_ms = 2;
  return config;
}

// `scans` scans of the still robot; one row per scan.
std::vector<std::vector<double>> scans_at_rest(const NoiseConfig& noise, std::uint64_t seed, int scans) {
  Simulation sim(arena(), Pose2D{}, every_step_sonar(), noise, seed);
  std::vector<std::vector<double>> rows;
  for (int i = 0; i < scans; ++i) {
    sim.step();
    rows.push_back(sim.sonar_scan().range_m);
  }
  return rows;
}

struct Stats {
  double mean = 0, sd = 0;
  int count = 0;
};
Stats stats(const std::vector<double>& xs) {
  Stats s;
  for (double x : xs) s.mean += x;
  s.count = static_cast<int>(xs.size());
  s.mean /= s.count;
  for (double x : xs) s.sd += (x - s.mean) * (x - s.mean);
  s.sd = std::sqrt(s.sd / (s.count - 1));
  return s;
}

TEST(SonarNoise, GaussianRangeNoiseAndBiasMatchTheirParameters) {
  const auto truth = scans_at_rest({}, 1, 1).front();
  NoiseConfig noise;
  noise.sonar.range_sd_m = 0.05;
  noise.sonar.bias_m = 0.1;
  const auto rows = scans_at_rest(noise, 7, 3000);
  std::vector<double> errors;
  for (const auto& row : rows) {
    for (int i = 0; i < 8; ++i) errors.push_back(row[i] - truth[i]);
  }
  const Stats s = stats(errors);  // 24000 samples: the mean's standard error is 0.0003
  EXPECT_NEAR(s.mean, 0.1, 0.002);
  EXPECT_NEAR(s.sd, 0.05, 0.002);
}

TEST(SonarNoise, DropoutAndSpuriousMaxRangeMatchTheirProbabilities) {
  NoiseConfig noise;
  noise.sonar.dropout_probability = 0.2;
  noise.sonar.spurious_max_range_probability = 0.1;
  const auto rows = scans_at_rest(noise, 11, 2500);
  int lost = 0, spurious = 0, total = 0;
  for (const auto& row : rows) {
    for (double r : row) {
      lost += r == no_echo;
      spurious += r == 5.0;
      ++total;
    }
  }
  // spurious returns come first; a dropout takes 20 % of the rest
  EXPECT_NEAR(static_cast<double>(spurious) / total, 0.1, 0.01);
  EXPECT_NEAR(static_cast<double>(lost) / total, 0.9 * 0.2, 0.012);
}

TEST(SonarNoise, DeadTransducersNeverEcho) {
  NoiseConfig noise;
  noise.sonar.dead = {0, 5};
  for (const auto& row : scans_at_rest(noise, 3, 50)) {
    EXPECT_EQ(row[0], no_echo);
    EXPECT_EQ(row[5], no_echo);
    EXPECT_LT(row[3], 5.0);
  }
}

TEST(SonarNoise, AStuckTransducerRepeatsItsLastReading) {
  Simulation sim(arena(), Pose2D{}, every_step_sonar());
  sim.place_obstacle(0, Pose2D{1.5, 0.1, 0.0});
  sim.step();
  const double before = sim.sonar_scan().range_m[3];
  EXPECT_NEAR(before, 1.5 - 0.15 - 0.166, 0.05);
  NoiseConfig noise;
  noise.sonar.stuck = {3};
  noise.sonar.range_sd_m = 0.05;
  sim.set_noise(noise);
  sim.park_obstacle(0);  // what it would see now is the wall, 2.8 m away
  for (int i = 0; i < 20; ++i) {
    sim.step();
    EXPECT_EQ(sim.sonar_scan().range_m[3], before);
    EXPECT_NE(sim.sonar_scan().range_m[4], before);
  }
  sim.set_noise(NoiseConfig{});  // revived
  sim.step();
  EXPECT_GT(sim.sonar_scan().range_m[3], 2.5);
}

TEST(SonarNoise, SameSeedRepeatsBitForBitAndAnotherSeedDiffers) {
  NoiseConfig noise;
  noise.sonar.range_sd_m = 0.03;
  noise.sonar.dropout_probability = 0.1;
  const auto a = scans_at_rest(noise, 42, 200);
  const auto b = scans_at_rest(noise, 42, 200);
  const auto c = scans_at_rest(noise, 43, 200);
  bool all_equal = true, any_differs = false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    all_equal = all_equal && std::memcmp(a[i].data(), b[i].data(), 8 * sizeof(double)) == 0;
    any_differs = any_differs || std::memcmp(a[i].data(), c[i].data(), 8 * sizeof(double)) != 0;
  }
  EXPECT_TRUE(all_equal);
  EXPECT_TRUE(any_differs);
}

// Per-step encoder errors: reported = true * (1 + scale) + slip_sd * sqrt(|true|) * N(0, 1).
struct EncoderSample {
  double truth, reported;
};
std::vector<EncoderSample> left_encoder_steps(const NoiseConfig& noise, std::uint64_t seed, int steps) {
  Simulation sim(arena(), Pose2D{-1.5, 0.0, 0.0}, {}, noise, seed);
  const mjModel* m = sim.model();
  const int adr = m->jnt_qposadr[mj_name2id(m, mjOBJ_JOINT, "left_wheel")];
  cera::MotorCommand command;
  command.v = 0.5;
  sim.set_motor_command(command);
  drive(sim, 0.5, 0.0, 0.5);  // up to speed
  // a step's sense() adds the wheel angle it starts from minus the one the step before started from
  std::vector<EncoderSample> samples;
  double angle_before = sim.data()->qpos[adr];
  sim.step();
  for (int i = 0; i < steps; ++i) {
    const double angle_now = sim.data()->qpos[adr];
    const double reported_before = sim.odometry().left_wheel_rad;
    sim.step();
    samples.push_back({angle_now - angle_before, sim.odometry().left_wheel_rad - reported_before});
    angle_before = angle_now;
  }
  return samples;
}

TEST(OdometryNoise, ScaleErrorAndSlipMatchTheirParameters) {
  NoiseConfig noise;
  noise.odometry.left_scale_error = 0.03;
  noise.odometry.slip_sd_per_sqrt_rad = 0.02;
  const auto samples = left_encoder_steps(noise, 5, 1200);
  std::vector<double> relative, slip;
  for (const auto& s : samples) {
    ASSERT_GT(s.truth, 0.0);
    relative.push_back((s.reported - s.truth) / s.truth);
    slip.push_back((s.reported - 1.03 * s.truth) / std::sqrt(s.truth));
  }
  const Stats r = stats(relative), g = stats(slip);
  EXPECT_NEAR(r.mean, 0.03, 0.01);
  EXPECT_NEAR(g.mean, 0.0, 0.003);
  EXPECT_NEAR(g.sd, 0.02, 0.0015);
}

TEST(OdometryNoise, ScaleErrorsMakeTheOdometryDrift) {
  NoiseConfig noise;
  noise.odometry.left_scale_error = 0.05;
  noise.odometry.right_scale_error = 0.05;
  Simulation sim(arena(), Pose2D{-1.5, 0.0, 0.0}, {}, noise);
  drive(sim, 0.4, 0.0, 5.0);
  const double truth = sim.ground_truth_pose().x + 1.5;
  EXPECT_NEAR(sim.odometry().x, 1.05 * truth, 0.01);
  noise.odometry.right_scale_error = 0.0;  // unequal: the odometry believes it turns right
  Simulation drifting(arena(), Pose2D{-1.5, 0.0, 0.0}, {}, noise);
  drive(drifting, 0.4, 0.0, 5.0);
  EXPECT_LT(drifting.odometry().theta, -0.1);
  EXPECT_NEAR(drifting.ground_truth_pose().theta, 0.0, 0.01);
}

TEST(OdometryNoise, SameSeedRepeatsAndStreamsAreIndependent) {
  NoiseConfig noise;
  noise.odometry.slip_sd_per_sqrt_rad = 0.05;
  const auto a = left_encoder_steps(noise, 9, 100);
  const auto b = left_encoder_steps(noise, 9, 100);
  NoiseConfig with_sonar_noise = noise;  // another sensor's settings do not shift this stream
  with_sonar_noise.sonar.range_sd_m = 0.1;
  with_sonar_noise.sonar.dropout_probability = 0.5;
  const auto c = left_encoder_steps(with_sonar_noise, 9, 100);
  const auto d = left_encoder_steps(noise, 10, 100);
  bool same = true, same_with_sonar = true, differs = false;
  for (int i = 0; i < 100; ++i) {
    same = same && a[i].reported == b[i].reported;
    same_with_sonar = same_with_sonar && a[i].reported == c[i].reported;
    differs = differs || a[i].reported != d[i].reported;
  }
  EXPECT_TRUE(same);
  EXPECT_TRUE(same_with_sonar);
  EXPECT_TRUE(differs);
}

TEST(Noise, BadSettingsNameTheField) {
  NoiseConfig noise;
  noise.sonar.dropout_probability = 1.5;
  try {
    validate(noise);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("SonarNoise.dropout_probability must be in [0, 1], got 1.5"),
              std::string::npos) << e.what();
  }
  noise = NoiseConfig{};
  noise.sonar.stuck = {8};
  EXPECT_THROW(validate(noise), std::invalid_argument);
  noise = NoiseConfig{};
  noise.odometry.slip_sd_per_sqrt_rad = -1;
  EXPECT_THROW(validate(noise), std::invalid_argument);
  Simulation sim(arena(), Pose2D{});
  noise = NoiseConfig{};
  noise.sonar.range_sd_m = std::nan("");
  EXPECT_THROW(sim.set_noise(noise), std::invalid_argument);
}

}  // namespace
}  // namespace robots

// The random model (src/cera/core/models/random_model.cpp): attention without a reason, at a
// random place around the robot every period; reproducible by seed.
#include <gtest/gtest.h>

#include <vector>

#include "core/core_test_support.hpp"

namespace cera::test {
namespace {

std::vector<Vec2> targets(std::uint64_t seed, int steps) {
  std::unique_ptr<CognitiveModel> model = make_model("random", {{"period_s", 1.0}}, seed);
  std::vector<Vec2> out;
  for (int i = 0; i < steps; ++i) {
    const CoreCommands c = model->step(input_at(i * 100, {}));
    if (c.attention) out.push_back(c.attention->target);
  }
  return out;
}

TEST(RandomModel, TheSameSeedGivesTheSameAttention) {
  const std::vector<Vec2> a = targets(7, 50), b = targets(7, 50);
  ASSERT_EQ(a.size(), 5u);  // one every second over five seconds
  EXPECT_EQ(a, b);
  EXPECT_NE(a, targets(8, 50));
}

TEST(RandomModel, TargetsLieWithinTheConfiguredRingAroundTheRobot) {
  const Pose2 robot{2.0, -1.0, 0.5};
  std::unique_ptr<CognitiveModel> model =
      make_model("random", {{"period_s", 0.1}, {"min_distance_m", 1.0}, {"max_distance_m", 2.0}});
  for (int i = 0; i < 100; ++i) {
    const CoreCommands c = model->step(input_at(i * 100, robot));
    ASSERT_TRUE(c.attention);
    const double d = (c.attention->target - robot.position()).norm();
    EXPECT_GE(d, 1.0 - 1e-9);
    EXPECT_LE(d, 2.0 + 1e-9);
    EXPECT_EQ(c.attention->reason, "random");
  }
}

TEST(RandomModel, RejectsAnEmptyRing) {
  EXPECT_THROW(make_model("random", {{"min_distance_m", 3.0}, {"max_distance_m", 2.0}}), std::invalid_argument);
}

}  // namespace
}  // namespace cera::test

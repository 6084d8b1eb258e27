// The curiosity model (src/cera/core/models/curiosity_model.cpp), the paper's rule-based
// emotional model: curiosity points attention at novelty CJ-indexes, fear of recent impacts
// repels it from where they happened, boredom turns it away from places already visited.
#include <gtest/gtest.h>

#include <map>
#include <string>

#include "core/core_test_support.hpp"

namespace cera::test {
namespace {

double emotion(const CognitiveModel& model, const std::string& name) {
  for (const auto& [n, v] : model.state()) {
    if (n == name) return v;
  }
  ADD_FAILURE() << "no state variable " << name;
  return -1.0;
}

// Two novelties: A is the better one (more unknown space behind it, same path distance).
const OdometryPoint kA{1.2, 0.9};
const OdometryPoint kB{-1.5, 0.9};
void add_both(CoreInput& in, cranium::ItemId first_id) {
  in.explicit_content.push_back(novelty(first_id, kA, 2.0, 100, in.now_ms));
  in.explicit_content.push_back(novelty(first_id + 1, kB, 2.0, 81, in.now_ms));
}

TEST(CuriosityModel, AttentionGoesToANoveltyPercept) {
  std::unique_ptr<CognitiveModel> model = make_model("curiosity");
  CoreInput in = input_at(0, {0.4, 0.9, 0.0});
  in.explicit_content.push_back(novelty(5, {3.0, -1.0}, 3.5, 60));
  const CoreCommands out = model->step(in);
  ASSERT_TRUE(out.attention);
  EXPECT_EQ(out.attention->target, (OdometryPoint{3.0, -1.0}));
  EXPECT_EQ(out.attention->reason, "curiosity");
  EXPECT_GT(emotion(*model, "curiosity"), 0.0);
  EXPECT_DOUBLE_EQ(emotion(*model, "fear"), 0.0);
}

TEST(CuriosityModel, PrefersTheLargerNoveltyWhenCalm) {
  std::unique_ptr<CognitiveModel> model = make_model("curiosity");
  CoreInput in = input_at(0, {0.4, 0.9, 0.0});
  add_both(in, 5);
  const CoreCommands out = model->step(in);
  ASSERT_TRUE(out.attention);
  EXPECT_EQ(out.attention->target, kA);
}

TEST(CuriosityModel, NoNoveltyNoAttention) {
  std::unique_ptr<CognitiveModel> model = make_model("curiosity");
  EXPECT_FALSE(model->step(input_at(0, {})).attention);
}

TEST(CuriosityModel, AnImpactMakesItAfraidAndRepelsAttentionFromThere) {
  std::unique_ptr<CognitiveModel> model = make_model("curiosity");
  const Pose2 robot{0.4, 0.9, 0.0};
  CoreInput in = input_at(0, robot);
  in.explicit_content.push_back(bump(3, robot, 0.0, 0));  // hit something ahead, towards A
  add_both(in, 5);
  const CoreCommands out = model->step(in);
  EXPECT_GT(emotion(*model, "fear"), 0.5);
  ASSERT_TRUE(out.attention);
  EXPECT_EQ(out.attention->target, kB);
  EXPECT_EQ(out.attention->reason, "curiosity_despite_fear");
  // fear makes the physical layer vigilant: a lower item threshold
  ASSERT_TRUE(out.physical);
  ASSERT_TRUE(out.physical->item_threshold);
  EXPECT_LT(*out.physical->item_threshold, 0.05);
}

TEST(CuriosityModel, FearFadesWithoutNewImpacts) {
  std::unique_ptr<CognitiveModel> model = make_model("curiosity");
  const Pose2 robot{0.4, 0.9, 0.0};
  CoreInput in = input_at(0, robot);
  in.explicit_content.push_back(bump(3, robot, 0.0, 0));
  model->step(in);
  const double afraid = emotion(*model, "fear");
  bool calmed = false;
  for (cranium::TimeMs t = 100; t <= 30000; t += 100) {
    const CoreCommands out = model->step(input_at(t, robot));
    // calm again: the physical layer's threshold goes back
    if (out.physical && out.physical->item_threshold && *out.physical->item_threshold >= 0.05) calmed = true;
  }
  EXPECT_LT(emotion(*model, "fear"), 0.1 * afraid);
  EXPECT_TRUE(calmed);
}

TEST(CuriosityModel, TheSameImpactSeenAgainIsNotNews) {
  std::unique_ptr<CognitiveModel> model = make_model("curiosity");
  const Pose2 robot{0.4, 0.9, 0.0};
  CoreInput in = input_at(0, robot);
  in.explicit_content.push_back(bump(3, robot, 0.0, 0));
  model->step(in);
  const double once = emotion(*model, "fear");
  in.now_ms = 100;  // the same winner again (it stays explicit for a while)
  model->step(in);
  EXPECT_LE(emotion(*model, "fear"), once);
}

TEST(CuriosityModel, LingeringInOnePlaceIsBoringAndVisitedPlacesLoseTheirPull) {
  std::unique_ptr<CognitiveModel> model = make_model("curiosity");
  const Pose2 robot{0.1, 0.1, 0.0};  // in the same 1 m cell as A = (0.9, 0.9)
  const OdometryPoint a{0.9, 0.9};
  for (cranium::TimeMs t = 0; t <= 40000; t += 100) model->step(input_at(t, robot));
  EXPECT_GT(emotion(*model, "boredom"), 0.9);

  CoreInput in = input_at(40100, robot);
  in.explicit_content.push_back(novelty(5, a, 2.0, 100, in.now_ms));
  in.explicit_content.push_back(novelty(6, kB, 2.0, 81, in.now_ms));
  const CoreCommands out = model->step(in);
  ASSERT_TRUE(out.attention);
  EXPECT_EQ(out.attention->target, kB);
  EXPECT_EQ(out.attention->reason, "boredom");

  // a model that has not lingered there takes A
  std::unique_ptr<CognitiveModel> fresh = make_model("curiosity");
  const CoreCommands fresh_out = fresh->step(in);
  ASSERT_TRUE(fresh_out.attention);
  EXPECT_EQ(fresh_out.attention->target, a);
}

TEST(CuriosityModel, AFailedGoalIsAvoidedLikeAnImpact) {
  std::unique_ptr<CognitiveModel> model = make_model("curiosity");
  const Pose2 robot{0.4, 0.9, 0.0};
  CoreInput in = input_at(0, robot);
  in.goal_reports.push_back(failed_goal(2, kA));
  add_both(in, 5);
  const CoreCommands out = model->step(in);
  ASSERT_TRUE(out.attention);
  EXPECT_EQ(out.attention->target, kB);
  EXPECT_GT(emotion(*model, "fear"), 0.0);
}

TEST(CuriosityModel, RejectsBadParameters) {
  EXPECT_THROW(make_model("curiosity", {{"distance_scale_m", 0.0}}), std::invalid_argument);
  EXPECT_THROW(make_model("curiosity", {{"novelty_memory_s", -1.0}}), std::invalid_argument);
}

}  // namespace
}  // namespace cera::test

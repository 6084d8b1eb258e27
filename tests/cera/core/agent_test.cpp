// The CERA agent (src/cera/core/agent.cpp): the layers wired over sensory-motor services.
// Loop (a) closes in the physical layer: a bump is answered by an evasive motor command in the
// very cycle it is sensed, before anything from the mission or core layers can arrive.
#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <utility>
#include <vector>

#include "cera/agent.hpp"
#include "core/core_test_support.hpp"
#include "physical/physical_fixture.hpp"

namespace cera::test {
namespace {

// Services over a world of the test's making: an open floor (no echoes) and bumpers the test
// presses; the motors record what they are told.
struct FakeServices {
  struct Sonar final : SonarService {
    std::vector<SonarTransducer> ring = pioneer_sonars();
    SonarScan scan;
    std::span<const SonarTransducer> transducers() const override { return ring; }
    SonarScan latest() const override { return scan; }
  } sonar;
  struct Bumper final : BumperService {
    std::vector<BumperPanel> array = pioneer_panels();
    std::vector<BumperContact> events;
    std::span<const BumperPanel> panels() const override { return array; }
    std::vector<bool> pressed() const override { return std::vector<bool>(array.size(), false); }
    std::vector<BumperContact> take_events() override { return std::exchange(events, {}); }
  } bumper;
  struct Odo final : OdometryService {
    Odometry odometry;
    Odometry latest() const override { return odometry; }
  } odometry;
  struct Motor final : MotorService {
    std::vector<MotorCommand> commands;
    MotorLimits limits() const override { return {}; }
    void command(const MotorCommand& c) override { commands.push_back(c); }
  } motor;

  SensoryMotorServices services() { return {sonar, bumper, odometry, motor}; }

  // Driving forward at v along x; a new sonar scan every 40 ms with no echo.
  void sense(cranium::TimeMs t, double v) {
    odometry.odometry = {t, v * t / 1000.0, 0.0, 0.0, v, 0.0, 0.0, 0.0};
    if (t % 40 == 0) {
      sonar.scan.time_ms = t;
      ++sonar.scan.sequence;
      sonar.scan.range_m.assign(sonar.ring.size(), std::numeric_limits<double>::infinity());
    }
  }
};

CeraConfig lockstep() {
  CeraConfig c;
  c.workers = 0;
  return c;
}

TEST(CeraAgent, ABumpIsAnsweredInTheCycleItIsSensedWithoutTheUpperLayers) {
  FakeServices world;
  CeraAgent agent(world.services(), lockstep(), make_model("curiosity"), nullptr);
  for (cranium::TimeMs t = 0; t <= 500; t += 10) {
    world.sense(t, 0.3);
    agent.cycle(t);
  }
  const std::size_t before = world.motor.commands.size();
  const std::uint64_t mission_posts = agent.counts().mission.posted;

  world.sense(510, 0.3);
  world.bumper.events = {{2, true, 505}};  // front centre panel
  agent.cycle(510);

  ASSERT_EQ(world.motor.commands.size(), before + 1);
  const MotorCommand& c = world.motor.commands.back();
  EXPECT_LT(c.v, 0.0);  // backing away
  EXPECT_EQ(c.stimulus_ms, 505);
  EXPECT_EQ(c.issued_ms, 510);
  EXPECT_EQ(agent.counts().evasive_behaviors, 1u);

  // the evasive behavior was made in the physical workspace from the bumper complex percept
  const std::vector<cranium::ItemView> behaviors =
      agent.physical_workspace().items(cranium::type_of<SimpleBehavior>());
  const auto evasive = std::find_if(behaviors.begin(), behaviors.end(), [](const cranium::ItemView& v) {
    return v->as<SimpleBehavior>().kind == SimpleBehaviorKind::evade_bump;
  });
  ASSERT_NE(evasive, behaviors.end());
  EXPECT_EQ((*evasive)->producer, "bump_reflex");
  EXPECT_EQ((*evasive)->as<SimpleBehavior>().priority, BehaviorPriority::reflex);
  ASSERT_EQ((*evasive)->provenance.size(), 1u);
  const std::optional<cranium::ItemView> percept = agent.physical_workspace().find((*evasive)->provenance[0]);
  ASSERT_TRUE(percept);
  EXPECT_TRUE((*percept)->is<BumperComplexPercept>());
  // the mission layer heard of the bump only afterwards, through the link
  EXPECT_GT(agent.counts().mission.posted, mission_posts);
}

TEST(CeraAgent, TheCoreLayerRunsEveryPeriodAndShowsTheModelState) {
  FakeServices world;
  CeraConfig config = lockstep();
  config.core.period_ms = 100;
  CeraAgent agent(world.services(), config, make_model("curiosity"), nullptr);
  for (cranium::TimeMs t = 0; t < 1000; t += 10) {
    world.sense(t, 0.0);
    agent.cycle(t);
  }
  EXPECT_EQ(agent.counts().core_cycles, 10u);
  const AgentSnapshot s = agent.snapshot();
  EXPECT_EQ(s.time_ms, 990);
  std::vector<std::string> names;
  for (const auto& [name, value] : s.model_state) names.push_back(name);
  EXPECT_EQ(names, (std::vector<std::string>{"curiosity", "fear", "boredom"}));
}

// A model that keeps what reached the core layer and attends to nothing.
class RecordingModel final : public CognitiveModel {
 public:
  explicit RecordingModel(std::vector<CoreInput>& seen) : seen_(seen) {}
  CoreCommands step(const CoreInput& in) override {
    seen_.push_back(in);
    return {};
  }

 private:
  std::vector<CoreInput>& seen_;
};

TEST(CeraAgent, EverythingThatReachesTheCoreLayerIsInTheOdometryFrameAndLandsWhereThePerceptIs) {
  // The robot stands at (2, 1) in the odometry frame, facing +y; transducer 3 (10 degrees left
  // of ahead) hears a wall 1 m away, then, from 1 s on, 2.5 m away: a surprise (mismatch).
  FakeServices world;
  const Pose2 pose{2.0, 1.0, deg_to_rad(90)};
  std::vector<CoreInput> seen;
  CeraAgent agent(world.services(), lockstep(), std::make_unique<RecordingModel>(seen), nullptr);
  for (cranium::TimeMs t = 0; t <= 3000; t += 10) {
    world.odometry.odometry = {t, pose.x, pose.y, pose.theta, 0.0, 0.0, 0.0, 0.0};
    if (t % 40 == 0) {
      world.sonar.scan.time_ms = t;
      ++world.sonar.scan.sequence;
      world.sonar.scan.range_m.assign(8, std::numeric_limits<double>::infinity());
      world.sonar.scan.range_m[3] = t < 1000 ? 1.0 : 2.5;
    }
    agent.cycle(t);
  }
  const SonarTransducer& s3 = world.sonar.ring[3];
  const auto wall_at = [&](double range) {  // in the odometry frame: the robot's pose is known
    return pose.to_odometry(RobotPoint(Vec2{s3.x, s3.y} + range * unit(s3.heading)));
  };

  int mismatches = 0, indexed = 0;
  for (const CoreInput& in : seen) {
    for (const auto* list : {&in.explicit_content, &in.signals, &in.behaviors, &in.goal_reports}) {
      for (const cranium::ItemView& v : *list) {
        if (v->index.referents().empty()) continue;
        ++indexed;
        EXPECT_EQ(frame_of(v->index), "odometry") << v->type->name;
      }
    }
    for (const cranium::ItemView& v : in.signals) {
      const OdometryPoint target = referent_in<OdometryFrame>(v->index);  // an attention target taken from it
      if (v->is<MismatchPercept>()) {
        ++mismatches;
        const MismatchPercept& m = v->as<MismatchPercept>();
        EXPECT_NEAR((target - wall_at(m.measured_m)).norm(), 0.0, 1e-9) << "mismatch at " << target.transpose();
      } else if (v->is<NoveltyPercept>()) {
        EXPECT_NEAR((target - v->as<NoveltyPercept>().target).norm(), 0.0, 1e-9);
      }
    }
  }
  EXPECT_GT(indexed, 0);
  EXPECT_GT(mismatches, 0);  // the surprise reached the core layer
}

TEST(CeraAgent, RejectsAMissingModelAndNegativeWorkers) {
  FakeServices world;
  EXPECT_THROW(CeraAgent(world.services(), lockstep(), nullptr, nullptr), std::invalid_argument);
  CeraConfig bad = lockstep();
  bad.workers = -1;
  EXPECT_THROW(CeraAgent(world.services(), bad, make_model("null"), nullptr), std::invalid_argument);
}

}  // namespace
}  // namespace cera::test

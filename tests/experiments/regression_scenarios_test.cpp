// The regression suite's scenarios (scenarios/regression/, run by CTest under the label
// "regression"): what the suite covers, and that its expectations catch a broken agent. A
// cognitive model can break the agent from the core layer: a parameter command that raises the
// physical workspace's processor threshold to the top of its range (1) silences the
// reflexes (and the rest of the physical layer).
#include <algorithm>
#include <set>

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include "experiments/episode.hpp"
#include "experiments_test_support.hpp"

namespace experiments {
namespace {

std::filesystem::path regression_dir() { return testing::source_dir() / "scenarios/regression"; }

std::vector<std::filesystem::path> regression_scenarios() {
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(regression_dir())) {
    if (e.path().extension() == ".xml") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

TEST(RegressionScenarios, AreShortLockstepEpisodesWithExpectationsCoveringEveryLoopNoiseModelAndMap) {
  const std::vector<std::filesystem::path> files = regression_scenarios();
  ASSERT_GE(files.size(), 8u);
  std::set<std::string> worlds, event_actions, expectation_kinds, metrics;
  bool sonar_noise = false, odometry_noise = false, bumper_noise = false, sonar_faults = false;
  for (const std::filesystem::path& file : files) {
    SCOPED_TRACE(file.string());
    const Scenario s = resolve_scenario(load_scenario(file));
    EXPECT_EQ(s.mode, robots::LoopMode::lockstep);
    EXPECT_GE(s.duration_s, 20.0);
    EXPECT_LE(s.duration_s, 60.0);
    EXPECT_FALSE(s.video.enabled);
    EXPECT_FALSE(s.expectations.empty());
    worlds.insert(s.world_file.filename().string());
    for (const ScriptedEvent& e : s.events) event_actions.insert(to_string(e.action));
    for (const Expectation& x : s.expectations) {
      expectation_kinds.insert(to_string(x.kind));
      if (x.kind == ExpectationKind::metric) metrics.insert(x.path);
    }
    const robots::SonarNoise& sonar = s.noise.sonar;
    sonar_noise |= sonar.range_sd_m > 0 || sonar.bias_m != 0;
    odometry_noise |= s.noise.odometry.slip_sd_per_sqrt_rad > 0 || s.noise.odometry.left_scale_error != 0;
    bumper_noise |= !s.noise.bumper.dead_panels.empty();
    sonar_faults |= !sonar.dead.empty() || !sonar.stuck.empty() || sonar.dropout_probability > 0 ||
                    sonar.spurious_max_range_probability > 0;
  }
  // both floor plans of ../shared/maps, and MJCF worlds
  EXPECT_TRUE(worlds.contains("cave.yaml"));
  EXPECT_TRUE(worlds.contains("simple_rooms.yaml"));
  EXPECT_TRUE(worlds.contains("office.xml"));
  EXPECT_TRUE(worlds.contains("maze.xml"));
  EXPECT_TRUE(sonar_noise && odometry_noise && bumper_noise && sonar_faults);
  for (const char* action : {"stick_sonar", "kill_sonar", "revive_sonar", "set", "push", "drop_obstacle"}) {
    EXPECT_TRUE(event_actions.contains(action)) << action;
  }
  // the reflex loop, the mission loop, the conscious loop
  for (const char* kind : {"bump_reflex", "coverage", "post", "metric"}) EXPECT_TRUE(expectation_kinds.contains(kind)) << kind;
  EXPECT_TRUE(metrics.contains("counts.context_commands"));
}

// Answers every core step with a parameter command no physical processor's activation reaches.
class ReflexSilencingModel final : public cera::CognitiveModel {
 public:
  explicit ReflexSilencingModel(cera::ModelContext&) {}
  cera::CoreCommands step(const cera::CoreInput&) override {
    cera::CoreCommands c;
    c.physical = cranium::ParameterCommand{};
    c.physical->processor_threshold = 1.0;  // the top of its range
    return c;
  }
};

nlohmann::json outcome(const nlohmann::json& expectations, const std::string& starts_with) {
  for (const nlohmann::json& x : expectations) {
    if (x["expectation"].get<std::string>().rfind(starts_with, 0) == 0) return x;
  }
  return {};
}

TEST(RegressionScenarios, ASilencedReflexFailsTheReflexScenariosBumpLatencyExpectation) {
  cera::ModelRegistry models;
  models.add<ReflexSilencingModel>("silencer", "silences the physical layer");
  Scenario s = load_scenario(regression_dir() / "reflex_bump.xml");
  set_parameter(s, "model.name", "silencer", "test", regression_dir(), models);
  s.model_params.clear();
  testing::TempDir dir;
  EpisodeOptions o;
  o.out_dir = dir.path();
  o.models = &models;
  const EpisodeResult r = run_episode(s, o);
  EXPECT_EQ(r.status, EpisodeStatus::failed_expectations) << r.metrics.message;
  const nlohmann::json x = nlohmann::json::parse(testing::read_file(dir / "metrics.json"))["expectations"];
  const nlohmann::json bump = outcome(x, "every bumper press");
  ASSERT_FALSE(bump.is_null()) << x.dump(1);
  EXPECT_EQ(bump["passed"], false) << bump.dump();
  EXPECT_NE(bump["note"].get<std::string>().find("no reflex answered the press"), std::string::npos) << bump.dump();
}

// The stuck-sonar scenario's mismatch is the fault's: without the stick, the same sonar's
// predictor raises none in the expectation's window, and the expectation fails.
TEST(RegressionScenarios, TheStuckSonarsMismatchExpectationFailsWithoutTheFault) {
  Scenario s = load_scenario(regression_dir() / "fault_stuck_sonar.xml");
  ASSERT_EQ(s.events.size(), 2u);
  EXPECT_EQ(s.events[0].action, EventAction::stick_sonar);
  s.events.clear();
  testing::TempDir dir;
  EpisodeOptions o;
  o.out_dir = dir.path();
  const EpisodeResult r = run_episode(s, o);
  EXPECT_EQ(r.status, EpisodeStatus::failed_expectations) << r.metrics.message;
  const nlohmann::json x = nlohmann::json::parse(testing::read_file(dir / "metrics.json"))["expectations"];
  const nlohmann::json post = outcome(x, "a post with signal mismatch in physical by sonar_predictor_1 within 1 s");
  ASSERT_FALSE(post.is_null()) << x.dump(1);
  EXPECT_EQ(post["passed"], false) << post.dump();
}

}  // namespace
}  // namespace experiments

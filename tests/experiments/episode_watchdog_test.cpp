// The watchdog on CERA cycles (label "episode"): a cognitive model that hangs ends the episode
// as model_hung, the process exits with code 3, and the folder holds what the episode had at
// its last finished cycle. A model that is merely slow, within the timeout, is left alone.
#include <chrono>
#include <thread>

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include "experiments/episode.hpp"
#include "experiments/output_files.hpp"
#include "experiments_test_support.hpp"

namespace experiments {
namespace {

// From its `hang_at`-th step on it sleeps `step_ms` per step (forever when step_ms < 0).
class StallingModel final : public cera::CognitiveModel {
 public:
  explicit StallingModel(cera::ModelContext& ctx)
      : hang_at_(static_cast<int>(ctx.params.get("hang_at", 10))), step_ms_(ctx.params.get("step_ms", -1)) {}
  cera::CoreCommands step(const cera::CoreInput&) override {
    if (++steps_ < hang_at_) return {};
    do std::this_thread::sleep_for(std::chrono::milliseconds(step_ms_ < 0 ? 1000 : static_cast<int>(step_ms_)));
    while (step_ms_ < 0);
    return {};
  }

 private:
  int hang_at_;
  double step_ms_;
  int steps_ = 0;
};

struct Stalling {
  cera::ModelRegistry models;
  Stalling() { models.add<StallingModel>("staller", "stalls"); }

  Scenario scenario(const std::string& params, const std::string& watchdog_ms) const {
    return parse_scenario("<scenario name=\"stall\">\n  <world mjcf=\"../models/mjcf/worlds/office.xml\"/>\n"
                          "  <model name=\"staller\" period_ms=\"100\"><params " + params + "/></model>\n"
                          "  <run duration_s=\"3\" watchdog_ms=\"" + watchdog_ms + "\"/>\n"
                          "  <video enabled=\"false\"/>\n</scenario>",
                          "stall.xml", testing::source_dir() / "scenarios", models);
  }
};

TEST(EpisodeWatchdog, AHungModelEndsTheProcessAsModelHungWithTheDataSoFarWritten) {
  GTEST_FLAG_SET(death_test_style, "fast");  // the child shares the parent's folder name
  const Stalling stalling;
  const Scenario s = stalling.scenario("hang_at=\"6\"", "300");  // the 6th core step is at t = 0.5 s
  testing::TempDir dir;
  EpisodeOptions o;
  o.out_dir = dir.path();
  o.models = &stalling.models;
  EXPECT_EXIT(run_episode(s, o), ::testing::ExitedWithCode(exit_code(EpisodeStatus::model_hung)), "");
  const nlohmann::json m = nlohmann::json::parse(testing::read_file(dir / "metrics.json"));
  EXPECT_EQ(m["status"], "model_hung");
  EXPECT_EQ(m["message"], "a CERA cycle at t = 0.5 s ran for more than 300 ms (the watchdog's run.watchdog_ms)");
  EXPECT_EQ(m["sim_time_s"], 0.49);  // the last cycle that finished
  EXPECT_EQ(m["cycles"], 50);
  EXPECT_FALSE(m["counts"].is_null());  // as sampled at t = 0
  const std::string trace = testing::read_trace(dir.path());
  EXPECT_NE(trace.find("{\"t\":490,"), std::string::npos);
  EXPECT_EQ(testing::read_file(dir / "coverage.csv").rfind("time_s,coverage\n0,", 0), 0u);
  EXPECT_TRUE(std::filesystem::exists(dir / "map.png"));
  EXPECT_FALSE(std::filesystem::exists(dir / "metrics.tmp.json"));
  EXPECT_FALSE(std::filesystem::exists(temporary_path(dir / "trace.jsonl.zst")));
  EXPECT_TRUE(std::filesystem::exists(dir / "trace.index.json"));
}

TEST(EpisodeWatchdog, ASlowModelWithinTheTimeoutIsLeftAlone) {
  const Stalling stalling;
  // every step from the 25th on takes 20 ms of wall time: well inside 2 s
  const Scenario s = stalling.scenario("hang_at=\"25\" step_ms=\"20\"", "2000");
  testing::TempDir dir;
  EpisodeOptions o;
  o.out_dir = dir.path();
  o.models = &stalling.models;
  const EpisodeResult r = run_episode(s, o);
  EXPECT_EQ(r.status, EpisodeStatus::completed) << r.metrics.message;
  EXPECT_EQ(r.metrics.sim_time_s, 3.0);
}

TEST(EpisodeWatchdog, ZeroTurnsItOff) {
  const Stalling stalling;
  // two steps of 400 ms: the 300 ms watchdog above would end this episode
  const Scenario s = stalling.scenario("hang_at=\"29\" step_ms=\"400\"", "0");
  EXPECT_EQ(s.watchdog_ms, 0);
  testing::TempDir dir;
  EpisodeOptions o;
  o.out_dir = dir.path();
  o.models = &stalling.models;
  EXPECT_EQ(run_episode(s, o).status, EpisodeStatus::completed);
}

}  // namespace
}  // namespace experiments

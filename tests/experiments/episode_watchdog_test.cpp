// The watchdog on CERA cycles (label "episode"): a cognitive model that hangs ends the episode
// as model_hung, the process exits with code 3, and the folder holds what the episode had at
// its last finished cycle. A model that is merely slow, within the timeout, is left alone. The
// CycleWatchdog tests check its hand-over with the CERA thread directly.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <future>
#include <memory>
#include <thread>

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include "episode_watchdog.hpp"
#include "experiments/episode.hpp"
#include "experiments/output_files.hpp"
#include "experiments_test_support.hpp"

namespace experiments {
namespace {

// From its `hang_at`-th step on it sleeps `step_ms` per step (forever when step_ms < 0), in 1 ms
// slices, as work that takes that long would (a stopped process resumes with the rest of it still
// to do); or with spin="1" keeps its core busy that long instead.
class StallingModel final : public cera::CognitiveModel {
 public:
  explicit StallingModel(cera::ModelContext& ctx)
      : hang_at_(static_cast<int>(ctx.params.get("hang_at", 10))),
        step_ms_(ctx.params.get("step_ms", -1)),
        spin_(ctx.params.get("spin", 0) != 0) {}
  cera::CoreCommands step(const cera::CoreInput&) override {
    if (++steps_ < hang_at_) return {};
    const int slices = step_ms_ < 0 ? 1000 : static_cast<int>(step_ms_);
    do {
      for (int i = 0; i < slices; ++i) {
        if (spin_) {
          const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(1);
          while (std::chrono::steady_clock::now() < until) spins_.fetch_add(1, std::memory_order_relaxed);
        } else {
          std::this_thread::sleep_for(std::chrono::milliseconds(1));
        }
      }
    } while (step_ms_ < 0);
    return {};
  }

 private:
  int hang_at_;
  double step_ms_;
  bool spin_;
  int steps_ = 0;
  std::atomic<std::uint64_t> spins_{0};
};

struct Stalling {
  cera::ModelRegistry models;
  Stalling() { models.add<StallingModel>("staller", "stalls"); }

  // The episode's folder and this registry.
  void into(EpisodeOptions& o, const std::filesystem::path& dir) const {
    o.out_dir = dir;
    o.models = &models;
  }

  Scenario scenario(const std::string& params, const std::string& watchdog_ms, const std::string& period_ms = "100",
                    const std::string& duration_s = "3") const {
    return parse_scenario("<scenario name=\"stall\">\n  <world mjcf=\"../models/mjcf/worlds/office.xml\"/>\n"
                          "  <model name=\"staller\" period_ms=\"" + period_ms + "\"><params " + params + "/></model>\n"
                          "  <run duration_s=\"" + duration_s + "\" watchdog_ms=\"" + watchdog_ms + "\"/>\n"
                          "  <video enabled=\"false\"/>\n</scenario>",
                          "stall.xml", testing::source_dir() / "scenarios", models);
  }
};

TEST(EpisodeWatchdog, AHungModelEndsTheProcessAsModelHungWithTheDataSoFarWritten) {
  GTEST_FLAG_SET(death_test_style, "fast");  // the child shares the parent's folder name
  const Stalling stalling;
  // the 6th core step is at t = 0.5 s; 1 s is well past a first cycle under TSan on a busy machine
  const Scenario s = stalling.scenario("hang_at=\"6\"", "1000");
  testing::TempDir dir;
  EpisodeOptions o;
  stalling.into(o, dir.path());
  EXPECT_EXIT(run_episode(s, o), ::testing::ExitedWithCode(exit_code(EpisodeStatus::model_hung)), "");
  const nlohmann::json m = nlohmann::json::parse(testing::read_file(dir / "metrics.json"));
  EXPECT_EQ(m["status"], "model_hung");
  EXPECT_EQ(m["message"], "a CERA cycle at t = 0.5 s ran for more than 1000 ms (the watchdog's run.watchdog_ms)");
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

// The first core step hangs: nothing was sampled yet (no coverage, no counts), and the folder is
// still written whole. Before the fix the watchdog's save read the last of no coverage samples
// and crashed (SIGSEGV), leaving scenario.xml and an empty temporary trace.
TEST(EpisodeWatchdog, AModelHungInItsFirstStepStillEndsAsModelHung) {
  GTEST_FLAG_SET(death_test_style, "fast");
  const Stalling stalling;
  const Scenario s = stalling.scenario("hang_at=\"1\"", "200");
  testing::TempDir dir;
  EpisodeOptions o;
  stalling.into(o, dir.path());
  o.on_hang = [](const EpisodeResult& r) { std::fprintf(stderr, "on_hang: %s\n", r.metrics.status.c_str()); };
  EXPECT_EXIT(run_episode(s, o), ::testing::ExitedWithCode(exit_code(EpisodeStatus::model_hung)), "on_hang: model_hung");
  const nlohmann::json m = nlohmann::json::parse(testing::read_file(dir / "metrics.json"));
  EXPECT_EQ(m["status"], "model_hung");
  EXPECT_EQ(m["message"], "a CERA cycle at t = 0 s ran for more than 200 ms (the watchdog's run.watchdog_ms)");
  EXPECT_EQ(m["coverage_final"], 0.0);
  EXPECT_EQ(m["cycles"], 0);
  EXPECT_TRUE(m["counts"].is_null());
  EXPECT_EQ(testing::read_file(dir / "coverage.csv"), "time_s,coverage\n0,0\n");  // nothing mapped at t = 0
  for (const char* name : {"trace.jsonl.zst", "trace.index.json", "map.png", "coverage.png", "scenario.xml"}) {
    EXPECT_TRUE(std::filesystem::exists(dir / name)) << name;
  }
  EXPECT_FALSE(std::filesystem::exists(temporary_path(dir / "trace.jsonl.zst")));
}

TEST(EpisodeWatchdog, ASlowModelWithinTheTimeoutIsLeftAlone) {
  const Stalling stalling;
  // every step from the 25th on takes 20 ms of wall time: well inside 2 s
  const Scenario s = stalling.scenario("hang_at=\"25\" step_ms=\"20\"", "2000");
  testing::TempDir dir;
  EpisodeOptions o;
  stalling.into(o, dir.path());
  const EpisodeResult r = run_episode(s, o);
  EXPECT_EQ(r.status, EpisodeStatus::completed) << r.metrics.message;
  EXPECT_EQ(r.metrics.sim_time_s, 3.0);
}

// A model that keeps its core busy (no sleep, no lock) is as hung as one that blocks.
TEST(EpisodeWatchdog, ASpinningModelEndsAsModelHungToo) {
  GTEST_FLAG_SET(death_test_style, "fast");
  const Stalling stalling;
  const Scenario s = stalling.scenario("hang_at=\"6\" spin=\"1\"", "300");
  testing::TempDir dir;
  EpisodeOptions o;
  stalling.into(o, dir.path());
  const auto start = std::chrono::steady_clock::now();
  EXPECT_EXIT(run_episode(s, o), ::testing::ExitedWithCode(exit_code(EpisodeStatus::model_hung)), "");
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(30));
  EXPECT_EQ(nlohmann::json::parse(testing::read_file(dir / "metrics.json"))["status"], "model_hung");
}

// The whole process stopped (SIGSTOP here; SIGTSTP, a suspended Slurm job and a frozen cgroup
// stop it the same way) for longer than the watchdog's timeout, in the middle of a cycle: time
// stopped is no hung model. Every core step of this model takes 20 ms, so the stop lands inside
// a cycle; before the fix the episode ended as model_hung on SIGCONT.
TEST(EpisodeWatchdog, AStoppedProcessIsNoHungModel) {
  const Stalling stalling;
  const Scenario s = stalling.scenario("hang_at=\"1\" step_ms=\"20\"", "1000", "10", "1");
  testing::TempDir dir;
  EpisodeOptions o;
  stalling.into(o, dir.path());
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) _exit(exit_code(run_episode(s, o).status));
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  kill(child, SIGSTOP);
  std::this_thread::sleep_for(std::chrono::milliseconds(1600));
  kill(child, SIGCONT);
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status));
  const nlohmann::json m = nlohmann::json::parse(testing::read_file(dir / "metrics.json"));
  EXPECT_EQ(WEXITSTATUS(status), 0) << m["message"];
  EXPECT_EQ(m["status"], "completed");
}

// A cycle that ends just after the watchdog decided it hung, while on_hang is about to save the
// episode as of the cycle before. Before the fix the CERA thread ran on (the loop stopped, the
// runner took its final snapshot and pushed coverage samples) beside on_hang's save, which read
// them: under TSan on a busy machine, where a slow first cycle trips a 300 ms watchdog,
// AHungModel... crashed at samples_.back() in finish. Now the cycle's end waits for the handler.
TEST(CycleWatchdog, ACycleThatEndsAfterTheWatchdogFiredIsHeldUntilTheHandlerIsDone) {
  std::promise<cranium::TimeMs> fired;
  std::future<cranium::TimeMs> fired_at = fired.get_future();
  std::promise<void> done;
  std::shared_future<void> handler_done = done.get_future().share();
  auto watchdog = std::make_unique<detail::CycleWatchdog>(std::chrono::milliseconds(40), [&](cranium::TimeMs at) {
    fired.set_value(at);
    handler_done.wait();  // as on_hang saving the episode (then it ends the process)
  });
  watchdog->cycle_started(70);
  ASSERT_EQ(fired_at.wait_for(std::chrono::seconds(10)), std::future_status::ready);
  EXPECT_EQ(fired_at.get(), 70);
  std::atomic<bool> ended{false};
  std::thread cera([&ended, w = watchdog.get()] {
    w->cycle_ended();  // the cycle was slow, not hung: it ends now
    ended = true;
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  EXPECT_FALSE(ended.load()) << "the CERA thread ran on while on_hang was saving the episode";
  done.set_value();
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  EXPECT_FALSE(ended.load());  // on_hang ends the process; nothing of the agent may run meanwhile
  watchdog.reset();            // a watchdog that ends lets it go
  cera.join();
  EXPECT_TRUE(ended.load());
}

TEST(CycleWatchdog, CyclesWithinTheTimeoutEndAtOnceAndNeverFire) {
  std::atomic<int> fired{0};
  detail::CycleWatchdog watchdog(std::chrono::milliseconds(200), [&](cranium::TimeMs) { ++fired; });
  for (int i = 0; i < 20; ++i) {
    watchdog.cycle_started(i * 10);
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    const auto before = std::chrono::steady_clock::now();
    watchdog.cycle_ended();
    EXPECT_LT(std::chrono::steady_clock::now() - before, std::chrono::milliseconds(50));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // no cycle runs: nothing to time
  EXPECT_EQ(fired.load(), 0);
}

TEST(EpisodeWatchdog, ZeroTurnsItOff) {
  const Stalling stalling;
  // two steps of 400 ms: the 300 ms watchdog above would end this episode
  const Scenario s = stalling.scenario("hang_at=\"29\" step_ms=\"400\"", "0");
  EXPECT_EQ(s.watchdog_ms, 0);
  testing::TempDir dir;
  EpisodeOptions o;
  stalling.into(o, dir.path());
  EXPECT_EQ(run_episode(s, o).status, EpisodeStatus::completed);
}

}  // namespace
}  // namespace experiments

// `cera sweep` and `cera compare` as users run them (src/experiments/src/sweep_command.cpp,
// sweep_runner.cpp, process.cpp), with episodes of a few simulated seconds: the acceptance
// (killed, resumed: the same summary as an uninterrupted run; sharded and merged: the same), a
// crashing episode failing alone, bad input, the comparison table.
#include <signal.h>

#include <atomic>
#include <chrono>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include "sweep_test_support.hpp"

namespace experiments {
namespace {

using Program = testing::CeraProcess;

// The cera binary with `args`, its stdout and stderr into dir/<name>.out and dir/<name>.err.
Program start(const std::vector<std::string>& args, const std::filesystem::path& dir, const std::string& name,
              const std::vector<std::string>& env = {}) {
  return testing::start_cera(args, dir / (name + ".out"), dir / (name + ".err"), env);
}

int run(const std::vector<std::string>& args, const std::filesystem::path& dir, const std::string& name,
        const std::vector<std::string>& env = {}) {
  return start(args, dir, name, env).wait();
}

// summary.csv without its wall-clock column.
std::string summary_without_wall_time(const std::filesystem::path& sweep_dir) {
  std::istringstream in(testing::read_file(sweep_dir / "summary.csv"));
  std::string line, out;
  std::getline(in, line);
  std::vector<std::string> header;
  for (std::stringstream s(line); std::getline(s, line, ',');) header.push_back(line);
  const auto wall = std::find(header.begin(), header.end(), "wall_time_s");
  EXPECT_EQ(wall, header.end() - 1) << "wall_time_s is expected last";
  in.seekg(0);
  while (std::getline(in, line)) out += line.substr(0, line.rfind(',')) + "\n";
  return out;
}

std::size_t count_of(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// The acceptance's sweep: 3 noise levels x 2 models x 3 seeds, 2 s episodes.
std::filesystem::path acceptance_sweep(const std::filesystem::path& dir) {
  testing::short_scenario(dir, 2.0);
  return testing::sweep_file(dir, "  <scenario file=\"short.xml\"/>\n  <seeds values=\"1-3\"/>\n"
                                  "  <vary path=\"noise.sonar.range_sd_m\" values=\"0, 0.02, 0.05\"/>\n"
                                  "  <vary path=\"model.name\" values=\"null, curiosity\"/>\n");
}

std::size_t complete_episodes(const std::filesystem::path& sweep_dir) {
  std::size_t n = 0;
  if (!std::filesystem::exists(sweep_dir)) return 0;
  for (const auto& e : std::filesystem::directory_iterator(sweep_dir)) n += has_complete_result(e.path());
  return n;
}

TEST(SweepCommand, AKilledAndResumedSweepEndsWithTheSummaryOfAnUninterruptedOne) {
  testing::TempDir dir;
  const std::filesystem::path file = acceptance_sweep(dir.path());
  ASSERT_EQ(run({"sweep", file.string(), "-j", "2", "--out", (dir / "whole").string()}, dir.path(), "whole"), 0)
      << testing::read_file(dir / "whole.err");
  const std::string whole = summary_without_wall_time(dir / "whole");
  EXPECT_EQ(count_of(whole, ",completed,"), 18u) << whole;

  // SIGTERM to the sweep once a third of its episodes are complete
  const Program killed = start({"sweep", file.string(), "-j", "2", "--out", (dir / "resumed").string()}, dir.path(), "killed");
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (complete_episodes(dir / "resumed") < 6 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  kill(killed.pid, SIGTERM);
  EXPECT_EQ(killed.wait(), 3) << testing::read_file(killed.err);
  EXPECT_NE(testing::read_file(killed.err).find("cera: sweep stopped; rerun it with --resume to finish it"), std::string::npos);
  const std::string partial = testing::read_file(dir / "resumed/summary.csv");
  const std::size_t done = count_of(partial, ",completed,");
  EXPECT_GE(done, 6u);
  EXPECT_LT(done, 18u);
  // the rest were stopped or never started: each recorded interrupted, none lost or counted complete
  EXPECT_GE(count_of(partial, ",interrupted,"), 1u) << partial;
  EXPECT_EQ(count_of(partial, ",missing,"), 0u) << partial;
  EXPECT_EQ(done + count_of(partial, ",interrupted,"), 18u) << partial;

  ASSERT_EQ(run({"sweep", file.string(), "-j", "2", "--resume", "--out", (dir / "resumed").string()}, dir.path(), "resume"), 0)
      << testing::read_file(dir / "resume.err");
  EXPECT_NE(testing::read_file(dir / "resume.out").find(std::to_string(done) + " complete already"), std::string::npos)
      << testing::read_file(dir / "resume.out");
  EXPECT_EQ(summary_without_wall_time(dir / "resumed"), whole);
}

// run_sweep with a stop requested before it starts: no episode runs, and each one it did not
// start is recorded interrupted (not started), except one an earlier run completed, which keeps
// its result; --resume then runs exactly the others.
TEST(SweepRunner, EpisodesAStoppedSweepDidNotStartAreRecordedInterrupted) {
  testing::TempDir dir;
  testing::short_scenario(dir.path(), 0.5);
  const std::filesystem::path file = testing::sweep_file(dir.path(), "<scenario file=\"short.xml\"/><seeds values=\"1-3\"/>");
  const std::filesystem::path out = dir / "out";
  ASSERT_EQ(run({"sweep", file.string(), "--shard", "2/3", "--out", out.string()}, dir.path(), "shard"), 0)
      << testing::read_file(dir / "shard.err");

  const Sweep sweep = load_sweep(file);
  const std::atomic<bool> stop{true};
  SweepOptions options;
  options.out_dir = out;
  options.jobs = 2;
  options.program = CERA_BINARY;
  options.stop = &stop;
  const SweepOutcome stopped = run_sweep(sweep, options);
  EXPECT_TRUE(stopped.stopped);
  EXPECT_EQ(stopped.episodes, 3u);
  EXPECT_EQ(stopped.completed + stopped.failed, 0u);
  EXPECT_EQ(stopped.interrupted, 3u);  // the outcome counts what this run did not finish

  merge_sweep(out);
  const std::string summary = testing::read_file(out / "summary.csv");
  EXPECT_NE(summary.find("\n0_seed1,1,interrupted,not started: the sweep was stopped,"), std::string::npos) << summary;
  EXPECT_NE(summary.find("\n1_seed2,2,completed,"), std::string::npos) << summary;
  EXPECT_NE(summary.find("\n2_seed3,3,interrupted,not started: the sweep was stopped,"), std::string::npos) << summary;
  EXPECT_FALSE(std::filesystem::exists(out / "0_seed1/cera.log"));  // no process was started

  ASSERT_EQ(run({"sweep", file.string(), "--resume", "--out", out.string()}, dir.path(), "resume"), 0)
      << testing::read_file(dir / "resume.err");
  EXPECT_NE(testing::read_file(dir / "resume.out").find("3 episodes: 2 completed, 1 complete already, 0 failed, 0 interrupted"),
            std::string::npos)
      << testing::read_file(dir / "resume.out");
  EXPECT_EQ(count_of(testing::read_file(out / "summary.csv"), ",completed,"), 3u);
}

TEST(SweepCommand, ShardsMergedGiveTheSummaryOfAnUnshardedRun) {
  testing::TempDir dir;
  const std::filesystem::path file = acceptance_sweep(dir.path());
  ASSERT_EQ(run({"sweep", file.string(), "-j", "2", "--out", (dir / "whole").string()}, dir.path(), "whole"), 0);
  // two machines' job array, each with its own shard, into one folder
  const Program first = start({"sweep", file.string(), "--shard", "1/2", "--out", (dir / "sharded").string()}, dir.path(), "s1");
  const Program second = start({"sweep", file.string(), "--shard", "2/2", "--out", (dir / "sharded").string()}, dir.path(), "s2");
  ASSERT_EQ(first.wait(), 0) << testing::read_file(first.err);
  ASSERT_EQ(second.wait(), 0) << testing::read_file(second.err);
  EXPECT_FALSE(std::filesystem::exists(dir / "sharded/summary.csv"));
  EXPECT_NE(testing::read_file(first.out).find("shard 1/2: 9 episodes: 9 completed"), std::string::npos)
      << testing::read_file(first.out);
  ASSERT_EQ(run({"sweep", "--merge", (dir / "sharded").string()}, dir.path(), "merge"), 0) << testing::read_file(dir / "merge.err");
  EXPECT_NE(testing::read_file(dir / "merge.out").find("merged 18 episodes: 18 complete"), std::string::npos);
  EXPECT_EQ(summary_without_wall_time(dir / "sharded"), summary_without_wall_time(dir / "whole"));
  for (const char* plot : {"coverage_vs_time.png", "final_coverage_vs_noise.sonar.range_sd_m.png", "final_coverage_vs_model.name.png"}) {
    EXPECT_TRUE(std::filesystem::exists(dir / "sharded" / plot)) << plot;
  }
}

TEST(SweepCommand, ACrashingEpisodeFailsAloneAndResumeRerunsIt) {
  testing::TempDir dir;
  testing::short_scenario(dir.path(), 1.0);
  const std::filesystem::path file =
      testing::sweep_file(dir.path(), "<scenario file=\"short.xml\"/><seeds values=\"1-3\"/>"
                                      "<vary path=\"cranium.workers\" values=\"1, 0\"/><set path=\"run.mode\" value=\"fast\"/>\n");
  // seed 2 segfaults (the test hook); workers 0 is refused in fast mode by the episode (exit 2)
  EXPECT_EQ(run({"sweep", file.string(), "-j", "2", "--out", (dir / "out").string()}, dir.path(), "crash",
                {"CERA_TEST_CRASH_SEED=2"}),
            3);
  const std::string summary = testing::read_file(dir / "out/summary.csv");
  EXPECT_NE(summary.find("1_cranium.workers=1_seed2,1,2,crashed,killed by signal 11 (SIGSEGV),"), std::string::npos) << summary;
  EXPECT_EQ(count_of(summary, ",completed,"), 2u) << summary;
  EXPECT_EQ(count_of(summary, "cranium.workers=0_seed"), 3u);
  EXPECT_EQ(count_of(summary, ",failed,"), 2u) << summary;  // seeds 1 and 3 of workers 0: exit code 2
  EXPECT_NE(testing::read_file(dir / "crash.err").find("crashed: killed by signal 11 (SIGSEGV)"), std::string::npos);

  // without the hook, --resume reruns the episodes without a complete result, and only those
  EXPECT_EQ(run({"sweep", file.string(), "--resume", "--out", (dir / "out").string()}, dir.path(), "resume"), 3);
  EXPECT_NE(testing::read_file(dir / "resume.out").find("6 episodes: 1 completed, 2 complete already, 3 failed"),
            std::string::npos)
      << testing::read_file(dir / "resume.out");
}

TEST(SweepCommand, BadInputExitsTwoWithTheFileAndLineAndRunsNothing) {
  testing::TempDir dir;
  testing::short_scenario(dir.path());
  const std::filesystem::path file = testing::sweep_file(
      dir.path(), "<scenario file=\"short.xml\"/>\n<seeds values=\"1\"/>\n<vary path=\"run.duration_s\" values=\"1, x\"/>\n");
  EXPECT_EQ(run({"sweep", file.string(), "--out", (dir / "out").string()}, dir.path(), "bad"), 2);
  const std::string bad = testing::read_file(dir / "bad.err");
  EXPECT_EQ(bad.rfind(file.string() + ":4: run.duration_s: expected a number in (0, ", 0), 0u) << bad;
  EXPECT_TRUE(bad.ends_with("got 'x'\n")) << bad;
  EXPECT_FALSE(std::filesystem::exists(dir / "out"));
  EXPECT_EQ(run({"sweep", "--merge", (dir / "nothing").string()}, dir.path(), "merge"), 2);
  EXPECT_EQ(run({"sweep", file.string(), "--shard", "3/2"}, dir.path(), "shard"), 2);
  EXPECT_EQ(testing::read_file(dir / "shard.err").rfind("cera: --shard: expected K/N with 1 <= K <= N, got '3/2'\n", 0), 0u);
}

TEST(SweepCommand, AFolderHoldingAnotherSweepIsRefused) {
  testing::TempDir dir;
  testing::short_scenario(dir.path(), 0.5);
  const std::filesystem::path one = testing::sweep_file(dir.path(), "<scenario file=\"short.xml\"/><seeds values=\"1\"/>");
  ASSERT_EQ(run({"sweep", one.string(), "--out", (dir / "out").string()}, dir.path(), "one"), 0) << testing::read_file(dir / "one.err");
  const std::filesystem::path two = testing::sweep_file(dir.path(), "<scenario file=\"short.xml\"/><seeds values=\"1-2\"/>");
  EXPECT_EQ(run({"sweep", two.string(), "--out", (dir / "out").string()}, dir.path(), "two"), 2);
  EXPECT_EQ(testing::read_file(dir / "two.err").rfind((dir / "out/sweep.xml").string() + ": this folder holds a different sweep", 0), 0u);
}

TEST(SweepCommand, ProgressIsOneLinePerEpisodeWithoutATerminal) {
  testing::TempDir dir;
  testing::short_scenario(dir.path(), 0.5);
  const std::filesystem::path file = testing::sweep_file(dir.path(), "<scenario file=\"short.xml\"/><seeds values=\"1-3\"/>");
  ASSERT_EQ(run({"sweep", file.string(), "--out", (dir / "out").string()}, dir.path(), "p"), 0);
  const std::string err = testing::read_file(dir / "p.err");
  EXPECT_EQ(err.rfind("sweep: 3 episodes to run\nsweep: [1/3] 0_seed1: completed (elapsed ", 0), 0u) << err;
  EXPECT_NE(err.find("sweep: [3/3] 2_seed3: completed"), std::string::npos) << err;
  EXPECT_EQ(err.find('\r'), std::string::npos);
}

// A merge with episodes missing or interrupted exited 0: a Slurm pipeline saw "done". It exits as
// `cera sweep` does: 0 only when every episode is complete.
TEST(SweepCommand, AMergeOfAnIncompleteSweepExitsThree) {
  testing::TempDir dir;
  testing::short_scenario(dir.path(), 0.3);
  const std::filesystem::path file = testing::sweep_file(dir.path(), "<scenario file=\"short.xml\"/><seeds values=\"1-3\"/>");
  const std::string out = (dir / "out").string();
  ASSERT_EQ(run({"sweep", file.string(), "--shard", "1/2", "--out", out}, dir.path(), "s1"), 0);
  EXPECT_EQ(run({"sweep", "--merge", out}, dir.path(), "merge1"), 3);
  EXPECT_EQ(testing::read_file(dir / "merge1.err"),
            "cera: not every episode is complete: 3 episodes: 2 complete, 0 failed or interrupted, 1 missing\n");
  EXPECT_TRUE(std::filesystem::exists(dir / "out/summary.csv"));  // written all the same
  ASSERT_EQ(run({"sweep", file.string(), "--shard", "2/2", "--out", out}, dir.path(), "s2"), 0);
  EXPECT_EQ(run({"sweep", "--merge", out}, dir.path(), "merge2"), 0) << testing::read_file(dir / "merge2.err");
  // exit.json of an episode that exited 0 said "failed"
  EXPECT_EQ(nlohmann::json::parse(testing::read_file(dir / "out/0_seed1/exit.json"))["status"], "completed");
}

// --resume after the base scenario (or a map it uses) was edited mixed 5 m and 2 m episodes in one
// condition and exited 0. The files' content hashes, recorded when the sweep started, catch it.
TEST(SweepCommand, AResumeAfterTheBaseScenarioOrItsMapChangedIsRefused) {
  testing::TempDir dir;
  for (const char* name : {"simple_rooms.yaml", "simple_rooms.png"}) {
    std::filesystem::copy_file(testing::source_dir() / "models/mjcf/maps" / name, dir / name);
  }
  const auto scenario = [&](const std::string& sonar) {
    testing::write_file(dir / "rooms.xml", "<scenario name=\"rooms\">\n  <world map=\"simple_rooms.yaml\"/>\n  <robot><sonar " +
                                               sonar + "/></robot>\n  <run duration_s=\"0.3\"/>\n  <video enabled=\"false\"/>\n"
                                               "  <trace level=\"none\"/>\n</scenario>\n");
  };
  scenario("max_range_m=\"5\"");
  const std::filesystem::path file = testing::sweep_file(dir.path(), "<scenario file=\"rooms.xml\"/><seeds values=\"1-2\"/>");
  const std::string out = (dir / "out").string();
  ASSERT_EQ(run({"sweep", file.string(), "--shard", "1/2", "--out", out}, dir.path(), "first"), 0) << testing::read_file(dir / "first.err");
  EXPECT_TRUE(std::filesystem::exists(dir / "out/inputs.json"));

  scenario("max_range_m=\"2\"");
  EXPECT_EQ(run({"sweep", file.string(), "--resume", "--out", out}, dir.path(), "edited"), 2);
  EXPECT_EQ(testing::read_file(dir / "edited.err"),
            (dir / "rooms.xml").string() + ": changed since the sweep in " + out +
                " started (its episodes so far read another version of it); restore the file, or run the changed sweep "
                "into a new --out\n");
  EXPECT_EQ(run({"sweep", file.string(), "--shard", "2/2", "--out", out}, dir.path(), "shard"), 2);  // another shard too
  EXPECT_FALSE(std::filesystem::exists(dir / "out/1_seed2/metrics.json"));

  scenario("max_range_m=\"5\"");  // restored: the same bytes
  testing::write_file(dir / "simple_rooms.png", testing::read_file(dir / "simple_rooms.png") + " ");  // the floor plan edited
  EXPECT_EQ(run({"sweep", file.string(), "--resume", "--out", out}, dir.path(), "map"), 2);
  EXPECT_EQ(testing::read_file(dir / "map.err").rfind((dir / "simple_rooms.png").string() + ": changed since the sweep", 0), 0u)
      << testing::read_file(dir / "map.err");
}

// Sweep surprises that are each caught before any episode runs, with the line.
TEST(SweepCommand, ConditionsThatCannotRunOrRepeatAnotherAreRefusedUpFront) {
  testing::TempDir dir;
  testing::short_scenario(dir.path(), 0.3);
  const auto refusal = [&](const std::string& body) {
    const std::filesystem::path file = testing::sweep_file(dir.path(), "<scenario file=\"short.xml\"/>\n<seeds values=\"1\"/>\n" + body);
    EXPECT_EQ(run({"sweep", file.string(), "--out", (dir / "out").string()}, dir.path(), "bad"), 2);
    EXPECT_FALSE(std::filesystem::exists(dir / "out"));
    return testing::read_file(dir / "bad.err");
  };
  const std::string f = (dir / "sweep_file.xml").string();
  // a parameter only one of the varied models has: the other's episodes failed one by one
  EXPECT_EQ(refusal("<vary path=\"model.name\" values=\"curiosity, null\"/>\n<set path=\"model.params.fear_gain\" value=\"2\"/>\n"),
            f + ":5: model.params.fear_gain: cognitive model 'null' has no parameter 'fear_gain'\n");
  // 0 and 0.0 were two conditions
  EXPECT_EQ(refusal("<vary path=\"noise.sonar.range_sd_m\" values=\"0, 0.0, 0.02\"/>\n"),
            f + ":4: <vary values>: '0' and '0.0' are the same value of noise.sonar.range_sd_m (one condition, listed twice)\n");
  // dead="1,2" was taken as dead="1 2"
  EXPECT_EQ(refusal("<set path=\"noise.sonar.dead\" value=\"1,2\"/>\n"),
            f + ":4: noise.sonar.dead: expected transducer indexes 0..7 separated by spaces, each once, got '1,2'\n");
}

// A sweep folder must be the sweep's: one holding other files (a user's folder) is refused.
TEST(SweepCommand, AFolderHoldingOtherFilesIsRefused) {
  testing::TempDir dir;
  testing::short_scenario(dir.path(), 0.3);
  const std::filesystem::path file = testing::sweep_file(dir.path(), "<scenario file=\"short.xml\"/><seeds values=\"1\"/>");
  EXPECT_EQ(run({"sweep", file.string(), "--out", dir.path().string()}, dir.path(), "mine"), 2);
  EXPECT_EQ(testing::read_file(dir / "mine.err"),
            dir.path().string() + ": the folder holds files but no sweep.xml: expected a new or empty folder, or the folder "
                                  "of this sweep (--out)\n");
  EXPECT_FALSE(std::filesystem::exists(dir / "summary.csv"));
}

// SIGHUP (the terminal closed) stops a sweep as SIGTERM does: its episodes end interrupted.
TEST(SweepCommand, SighupStopsTheSweepCleanly) {
  testing::TempDir dir;
  testing::short_scenario(dir.path(), 600.0);
  const std::filesystem::path file = testing::sweep_file(dir.path(), "<scenario file=\"short.xml\"/><seeds values=\"1-2\"/>");
  const Program p = start({"sweep", file.string(), "-j", "2", "--out", (dir / "out").string()}, dir.path(), "hup");
  ASSERT_TRUE(testing::wait_for_file(dir / "out/1_seed2/scenario.xml"));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  kill(p.pid, SIGHUP);
  EXPECT_EQ(p.wait(), 3) << testing::read_file(p.err);
  const std::string summary = testing::read_file(dir / "out/summary.csv");
  EXPECT_EQ(count_of(summary, ",interrupted,"), 2u) << summary;
  for (const char* episode : {"0_seed1", "1_seed2"}) {
    EXPECT_EQ(nlohmann::json::parse(testing::read_file(dir / "out" / episode / "metrics.json"))["status"], "interrupted");
  }
}

TEST(CompareCommand, RunsEachModelOnTheSameScenarioAndPrintsTheTable) {
  testing::TempDir dir;
  const std::filesystem::path scenario = testing::short_scenario(dir.path(), 2.0);
  ASSERT_EQ(run({"compare", scenario.string(), "--models", "null,frontier", "--seeds", "1-2", "-j2", "--out",
                 (dir / "cmp").string()},
                dir.path(), "cmp"),
            0)
      << testing::read_file(dir / "cmp.err");
  const std::string out = testing::read_file(dir / "cmp.out");
  EXPECT_NE(out.find("\n| model.name | episodes | coverage_final |"), std::string::npos) << out;
  EXPECT_NE(out.find("\n| null | 2/2 | "), std::string::npos) << out;
  EXPECT_NE(out.find("\n| frontier | 2/2 | "), std::string::npos) << out;
  EXPECT_NE(out.find(testing::read_file(dir / "cmp/compare.md")), std::string::npos);
  for (const char* file : {"summary.csv", "aggregate.csv", "coverage_vs_time.png", "final_coverage_vs_model.name.png"}) {
    EXPECT_TRUE(std::filesystem::exists(dir / "cmp" / file)) << file;
  }
  // the comparison's report links each episode's own
  const nlohmann::json report = testing::report_page_data(dir / "cmp/report.html");
  ASSERT_EQ(report["episodes"].size(), 4u);
  for (const nlohmann::json& e : report["episodes"]) {
    EXPECT_TRUE(e["report"].get<bool>()) << e["folder"];
    EXPECT_TRUE(std::filesystem::exists(dir / "cmp" / e["folder"].get<std::string>() / "report.html")) << e["folder"];
  }
  EXPECT_EQ(run({"compare", scenario.string(), "--models", "null,nope", "--out", (dir / "bad").string()}, dir.path(), "bad"), 2);
  EXPECT_EQ(testing::read_file(dir / "bad.err").rfind("--models: model.name: ", 0), 0u) << testing::read_file(dir / "bad.err");
}

}  // namespace
}  // namespace experiments

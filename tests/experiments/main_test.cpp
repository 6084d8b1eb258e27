// The `cera` program as users run it (label "episode"): exit codes, the summary line, SIGINT,
// and a renderer that fails without stopping the episode. Each case is its own process.
#include <signal.h>
#include <sys/stat.h>

#include <chrono>
#include <set>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include "experiments_test_support.hpp"

namespace experiments {
namespace {

using Process = testing::CeraProcess;

// The cera binary with `args`, stdout and stderr to files in `dir`, plus `env` entries.
Process start(const std::vector<std::string>& args, const std::filesystem::path& dir,
              const std::vector<std::string>& env = {}) {
  return testing::start_cera(args, dir / "stdout.txt", dir / "stderr.txt", env);
}

// The same, run from `dir` as its working folder (where results/ would appear).
Process start_in(const std::vector<std::string>& args, const std::filesystem::path& dir) {
  const std::filesystem::path cwd = std::filesystem::current_path();
  std::filesystem::current_path(dir);  // the child inherits it
  const Process p = start(args, dir);
  std::filesystem::current_path(cwd);
  return p;
}

// A short office scenario file in `dir`.
std::filesystem::path scenario_in(const std::filesystem::path& dir, const std::string& extra = "") {
  const std::filesystem::path file = dir / "short.xml";
  testing::write_file(file, "<scenario name=\"short\">\n  <world mjcf=\"" + testing::world_file("office").string() +
                                "\"/>\n  <run duration_s=\"2\"/>\n  <video width=\"160\" height=\"120\" fps=\"5\"/>\n" +
                                extra + "</scenario>\n");
  return file;
}

nlohmann::json metrics_of(const std::filesystem::path& dir) {
  return nlohmann::json::parse(testing::read_file(dir / "metrics.json"));
}

TEST(CeraProgram, ACompletedEpisodeExitsZeroAndSaysWhereItsFolderIs) {
  testing::TempDir dir;
  const Process p = start({"run", scenario_in(dir.path()).string(), "--no-video", "--out", (dir / "ep").string()}, dir.path());
  EXPECT_EQ(p.wait(), 0) << testing::read_file(p.err);
  const std::string out = testing::read_file(p.out);
  EXPECT_EQ(out.rfind("completed: short (office, curiosity, seed 1, lockstep): coverage ", 0), 0u) << out;
  EXPECT_NE(out.find("-> " + (dir / "ep").string() + "\n"), std::string::npos) << out;
  EXPECT_EQ(metrics_of(dir / "ep")["status"], "completed");
}

// The program links the models' library as the test programs do (whole: each model file only
// registers itself); this proves the linked program lost none of them.
TEST(CeraProgram, ModelsListsTheModelOfEveryModelFile) {
  testing::TempDir dir;
  const Process p = start({"models"}, dir.path());
  ASSERT_EQ(p.wait(), 0) << testing::read_file(p.err);
  std::istringstream lines(testing::read_file(p.out));
  std::set<std::string> listed;
  for (std::string line; std::getline(lines, line);) {
    if (line.starts_with("python:")) continue;  // the program's family of Python models (python_models.hpp)
    listed.insert(line.substr(0, line.find(' ')));
  }
  std::set<std::string> files, registered;
  for (const auto& entry : std::filesystem::directory_iterator(testing::source_dir() / "src/cera/core/models"))
    if (entry.path().extension() == ".cpp") files.insert(entry.path().filename().string());
  std::set<std::string> registered_from;
  for (const cera::ModelInfo* m : cera::ModelRegistry::builtin().list()) {
    registered.insert(m->name);
    registered_from.insert(std::filesystem::path(m->source_file).filename().string());
  }
  EXPECT_EQ(registered_from, files);  // this test program's registry has every file's model ...
  EXPECT_EQ(listed, registered);      // ... and so has the program
}

TEST(CeraProgram, WithoutOutItWritesUnderResultsInTheCurrentFolder) {
  testing::TempDir dir;
  const std::filesystem::path scenario = scenario_in(dir.path());
  const std::filesystem::path cwd = std::filesystem::current_path();
  std::filesystem::current_path(dir.path());  // the child inherits it
  const Process p = start({"run", scenario.string(), "--no-video", "--seed", "4", "--duration", "0.5"}, dir.path());
  std::filesystem::current_path(cwd);
  EXPECT_EQ(p.wait(), 0) << testing::read_file(p.err);
  EXPECT_EQ(metrics_of(dir / "results/short-curiosity-seed4")["seed"], 4);
}

// Starts a long episode, sends `signal` once it runs, and checks what it left.
void expect_interrupted_by(int signal) {
  testing::TempDir dir;
  const Process p = start({"run", scenario_in(dir.path()).string(), "--no-video", "--duration", "600", "--out",
                           (dir / "ep").string()},
                          dir.path());
  // wait until the episode runs (its coverage has been sampled at least once), then interrupt
  ASSERT_TRUE(testing::wait_for_file(dir / "ep/scenario.xml"));
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  kill(p.pid, signal);
  EXPECT_EQ(p.wait(), 3) << testing::read_file(p.err);
  const nlohmann::json m = metrics_of(dir / "ep");
  EXPECT_EQ(m["status"], "interrupted");
  EXPECT_LT(m["sim_time_s"].get<double>(), 600.0);
  EXPECT_TRUE(std::filesystem::exists(dir / "ep/map.png"));
  EXPECT_TRUE(std::filesystem::exists(dir / "ep/coverage.csv"));
  EXPECT_NE(testing::read_file(p.err).find("cera: interrupted: stop requested at t = "), std::string::npos);
}

// SIGHUP (a closed terminal, a batch system) is a stop too: it gave exit 129 and no metrics.json.
TEST(CeraProgram, SighupInterruptsTheEpisodeAndItsDataIsWritten) { expect_interrupted_by(SIGHUP); }

// Two stop signals about 50 ms apart, video on: exit 130, no metrics.json and a 48-byte
// video.mp4.partial.mp4 before the fix. The second may cut the clean-up short (the video is
// dropped), never the metrics.
void expect_a_second_signal_to_keep_the_metrics(int signal) {
  testing::TempDir dir;
  const Process p = start({"run", scenario_in(dir.path()).string(), "--duration", "600", "--out", (dir / "ep").string()},
                          dir.path());
  ASSERT_TRUE(testing::wait_for_file(dir / "ep/video.mp4.partial.mp4"));
  std::this_thread::sleep_for(std::chrono::milliseconds(1000));
  kill(p.pid, signal);
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  kill(p.pid, signal);
  EXPECT_EQ(p.wait(), 3) << testing::read_file(p.err);
  const nlohmann::json m = metrics_of(dir / "ep");
  EXPECT_EQ(m["status"], "interrupted");
  if (std::filesystem::exists(dir / "ep/video.mp4")) {
    EXPECT_TRUE(m["video"]["written"].get<bool>());  // finished before the second signal came
  } else {
    EXPECT_FALSE(m["video"]["written"].get<bool>());
    EXPECT_EQ(m["video_error"], "interrupted: a second stop signal came before the video was finished");
  }
  for (const auto& e : std::filesystem::directory_iterator(dir / "ep")) {
    EXPECT_EQ(e.path().filename().string().find("partial"), std::string::npos) << e.path();
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
  }
}

TEST(CeraProgram, ASecondSigintShortensTheCleanUpButKeepsTheMetrics) { expect_a_second_signal_to_keep_the_metrics(SIGINT); }

TEST(CeraProgram, ASecondSigtermShortensTheCleanUpButKeepsTheMetrics) { expect_a_second_signal_to_keep_the_metrics(SIGTERM); }

TEST(CeraProgram, SigintInterruptsTheEpisodeAndItsDataIsWritten) { expect_interrupted_by(SIGINT); }

TEST(CeraProgram, SigtermInterruptsTheEpisodeAndItsDataIsWritten) { expect_interrupted_by(SIGTERM); }

// A watchdog shorter than any real cycle: the first cycle outruns it, before the first coverage
// sample (this crashed with SIGSEGV, leaving a scenario.xml and an empty trace.tmp.jsonl).
TEST(CeraProgram, AWatchdogFiringBeforeTheFirstSampleEndsAsModelHung) {
  testing::TempDir dir;
  const Process p = start({"run", scenario_in(dir.path()).string(), "--no-video", "--duration", "5", "--set",
                           "run.watchdog_ms=1", "--out", (dir / "ep").string()},
                          dir.path());
  EXPECT_EQ(p.wait(), 3) << testing::read_file(p.err);
  EXPECT_EQ(metrics_of(dir / "ep")["status"], "model_hung");
  const std::string err = testing::read_file(p.err);
  EXPECT_EQ(err.rfind("cera: model_hung: a CERA cycle at t = ", 0), 0u) << err;
  EXPECT_NE(testing::read_file(p.out).find("model_hung: short (office"), std::string::npos);
  for (const auto& e : std::filesystem::directory_iterator(dir / "ep")) {
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
  }
}

// True once `pid` is stopped (state T in /proc/PID/stat), within 200 ms.
bool stopped_soon(pid_t pid) {
  for (int i = 0; i < 20; ++i) {
    const std::string stat = testing::read_file("/proc/" + std::to_string(pid) + "/stat");
    const std::size_t paren = stat.rfind(')');
    if (paren != std::string::npos && paren + 2 < stat.size() && stat[paren + 2] == 'T') return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

// Ctrl-Z (SIGTSTP) for longer than the watchdog, then SIGCONT: the whole process was stopped, no
// model hung. Four stops of 1.3 s under a 1 s watchdog: before the fix each one that landed in a
// cycle (about half) ended the episode as model_hung.
TEST(CeraProgram, SuspendedAndContinuedItIsNoHungModel) {
  testing::TempDir dir;
  const Process p = start({"run", scenario_in(dir.path()).string(), "--no-video", "--duration", "100000", "--trace", "none",
                           "--set", "run.watchdog_ms=1000", "--out", (dir / "ep").string()},
                          dir.path());
  ASSERT_TRUE(testing::wait_for_file(dir / "ep/scenario.xml"));
  for (int i = 0; i < 4; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    kill(p.pid, SIGTSTP);
    // in an orphaned process group (a test runner in a session of its own) SIGTSTP is discarded:
    // SIGSTOP then stops it the same way
    if (!stopped_soon(p.pid)) kill(p.pid, SIGSTOP);
    ASSERT_TRUE(stopped_soon(p.pid));
    std::this_thread::sleep_for(std::chrono::milliseconds(1300));
    kill(p.pid, SIGCONT);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  kill(p.pid, SIGTERM);
  EXPECT_EQ(p.wait(), 3) << testing::read_file(p.err);
  EXPECT_EQ(metrics_of(dir / "ep")["status"], "interrupted") << testing::read_file(p.err);
}

TEST(CeraProgram, FailedExpectationsExitFourAndSayWhich) {
  testing::TempDir dir;
  const std::filesystem::path file =
      scenario_in(dir.path(), "  <expectations>\n    <metric path=\"bumper_events\" min=\"1\"/>\n  </expectations>\n");
  const Process p = start({"run", file.string(), "--no-video", "--out", (dir / "ep").string()}, dir.path());
  EXPECT_EQ(p.wait(), 4);
  EXPECT_EQ(metrics_of(dir / "ep")["status"], "failed_expectations");
  EXPECT_NE(testing::read_file(p.err).find("cera: failed_expectations: 1 of 1 expectations failed: bumper_events >= 1 "
                                           "(bumper_events = 0, off by 1; " + file.string() + ":6)"),
            std::string::npos)
      << testing::read_file(p.err);
}

TEST(CeraProgram, AFailingRendererDropsTheVideoButNotTheEpisode) {
  testing::TempDir dir;
  const Process p = start({"run", scenario_in(dir.path()).string(), "--out", (dir / "ep").string()}, dir.path(),
                          {"CERA_RENDER_FAIL=1"});
  EXPECT_EQ(p.wait(), 0) << testing::read_file(p.err);
  const nlohmann::json m = metrics_of(dir / "ep");
  EXPECT_EQ(m["status"], "completed");
  ASSERT_TRUE(m["video_error"].is_string()) << m.dump();
  EXPECT_EQ(m["video_error"].get<std::string>().rfind("render_error: ", 0), 0u);
  EXPECT_EQ(m["video"]["written"], false);
  for (const auto& e : std::filesystem::directory_iterator(dir / "ep")) {
    EXPECT_EQ(e.path().filename().string().find("video"), std::string::npos) << e.path();
  }
  EXPECT_NE(testing::read_file(p.err).find("cera: video dropped: render_error: "), std::string::npos);
}

TEST(CeraProgram, BadInputExitsTwoWithTheFileAndLine) {
  testing::TempDir dir;
  const std::filesystem::path bad = scenario_in(dir.path(), "  <run seed=\"x\"/>\n");
  const Process p = start({"run", bad.string()}, dir.path());
  EXPECT_EQ(p.wait(), 2);
  EXPECT_EQ(testing::read_file(p.err), bad.string() + ":5: duplicate element <run> (first given at " + bad.string() + ":3)\n");
}

// cera run /dev/zero grew to 24 GB and ignored SIGTERM for 84 s; a FIFO blocked for ever; a
// 200 MB scenario was accepted. Each is refused at once: one line, exit 2, nothing written.
TEST(CeraProgram, DevicesFifosAndHugeInputsAreRefusedAtOnce) {
  testing::TempDir dir;
  const std::filesystem::path fifo = dir / "fifo.xml";
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  const std::filesystem::path huge = dir / "huge.xml";
  testing::write_file(huge, "<scenario>");
  std::filesystem::resize_file(huge, std::uintmax_t{200} << 20);
  struct Case {
    std::vector<std::string> args;
    std::string err;
  };
  const Case cases[] = {
      {{"run", "/dev/zero"}, "/dev/zero: is a device, not a file (expected a scenario file)\n"},
      {{"run", fifo.string()}, fifo.string() + ": is a FIFO, not a file (expected a scenario file)\n"},
      {{"run", huge.string()}, huge.string() + ": is 209715200 bytes, more than the 1048576 bytes allowed (expected a scenario file)\n"},
      {{"run", dir.path().string()}, dir.path().string() + ": is a folder, not a file (expected a scenario file)\n"},
      {{"sweep", "/dev/zero"}, "/dev/zero: is a device, not a file (expected a sweep file)\n"},
      {{"compare", fifo.string()}, fifo.string() + ": is a FIFO, not a file (expected a scenario file)\n"},
  };
  for (const Case& c : cases) {
    const auto start = std::chrono::steady_clock::now();
    const Process p = start_in(c.args, dir.path());
    EXPECT_EQ(p.wait(), 2) << c.args[1];
    EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(20)) << c.args[1];
    EXPECT_EQ(testing::read_file(p.err), c.err);
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "results"));
}

TEST(CeraProgram, ModelsListsTheModels) {
  testing::TempDir dir;
  const Process p = start({"models"}, dir.path());
  EXPECT_EQ(p.wait(), 0);
  EXPECT_NE(testing::read_file(p.out).find("curiosity"), std::string::npos);
}

}  // namespace
}  // namespace experiments

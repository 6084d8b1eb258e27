// Where `cera run --out DIR` may write (src/experiments/src/episode_folder.cpp), as users run it:
// never over files cera did not write, one run at a time per folder, every check before the
// folder is touched, and a path that cannot be a folder said in one line (exit 2).
#include <sys/stat.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include "experiments_test_support.hpp"

namespace experiments {
namespace {

using Process = testing::CeraProcess;

Process launch(const std::vector<std::string>& args, const std::filesystem::path& dir, const std::string& name = "cera",
              const std::vector<std::string>& env = {}) {
  return testing::start_cera(args, dir / (name + ".out"), dir / (name + ".err"), env);
}

// A short office scenario (no trace, no video) in `dir`.
std::filesystem::path own_scenario(const std::filesystem::path& dir, const std::string& name = "short.xml",
                                     const std::string& model = "curiosity", double duration_s = 1.0) {
  const std::filesystem::path file = dir / name;
  testing::write_file(file, "<!-- my own scenario, with my comments -->\n<scenario name=\"short\">\n  <world mjcf=\"" +
                                testing::world_file("office").string() + "\"/>\n  <model name=\"" + model +
                                "\"/>\n  <run duration_s=\"" + std::to_string(duration_s) +
                                "\"/>\n  <video enabled=\"false\"/>\n  <trace level=\"none\"/>\n</scenario>\n");
  return file;
}

// Every file of `dir` (names and contents).
std::map<std::string, std::string> folder_contents(const std::filesystem::path& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.is_regular_file()) out[e.path().filename().string()] = testing::read_file(e.path());
  }
  return out;
}

// A user's folder: their own scenario.xml (comments included) and floor plan. Before the fix
// `cera run scenario.xml --out .` exited 0 after overwriting them.
TEST(EpisodeFolder, AFolderHoldingTheUsersOwnFilesIsRefusedAndLeftAsItWas) {
  testing::TempDir dir;
  const std::filesystem::path work = dir / "work";
  std::filesystem::create_directories(work);
  own_scenario(work, "scenario.xml");
  testing::write_file(work / "map.yaml", "image: map.png\nresolution: 0.05\norigin: [0, 0, 0]\n");
  testing::write_file(work / "map.png", "my floor plan");
  const auto before = folder_contents(work);
  const Process p = launch({"run", (work / "scenario.xml").string(), "--out", work.string() + "/.", "--no-video"}, dir.path());
  EXPECT_EQ(p.wait(), 2);
  EXPECT_EQ(testing::read_file(p.err), work.string() + "/.: the folder holds files that cera did not write ('map.png', "
                                        "'map.yaml', 'scenario.xml'); expected a new or empty folder, or an episode "
                                        "folder of cera's (--out)\n");
  EXPECT_EQ(folder_contents(work), before);
}

TEST(EpisodeFolder, TheRootFolderIsRefused) {
  testing::TempDir dir;
  const Process p = launch({"run", own_scenario(dir.path()).string(), "--out", "/", "--duration", "0.1"}, dir.path());
  EXPECT_EQ(p.wait(), 2);
  EXPECT_EQ(testing::read_file(p.err).rfind("/: the folder holds files that cera did not write (", 0), 0u)
      << testing::read_file(p.err);
  EXPECT_FALSE(std::filesystem::exists("/metrics.json"));
  EXPECT_FALSE(std::filesystem::exists("/" + std::string(".cera-episode")));
}

// A rerun into an episode folder stays allowed: the marker says whose it is. So does an episode
// folder written before the marker existed (only episode files, cera's own scenario.xml).
TEST(EpisodeFolder, EpisodeFoldersCanBeWrittenAgain) {
  testing::TempDir dir;
  const std::filesystem::path scenario = own_scenario(dir.path());
  const std::filesystem::path ep = dir / "ep";
  ASSERT_EQ(launch({"run", scenario.string(), "--out", ep.string(), "--duration", "0.2"}, dir.path(), "a").wait(), 0)
      << testing::read_file(dir / "a.err");
  EXPECT_TRUE(std::filesystem::exists(ep / ".cera-episode"));
  ASSERT_EQ(launch({"run", scenario.string(), "--out", ep.string(), "--duration", "0.3"}, dir.path(), "b").wait(), 0)
      << testing::read_file(dir / "b.err");
  EXPECT_EQ(nlohmann::json::parse(testing::read_file(ep / "metrics.json"))["sim_time_s"], 0.3);

  std::filesystem::remove(ep / ".cera-episode");  // as an older cera left it
  ASSERT_EQ(launch({"run", scenario.string(), "--out", ep.string(), "--duration", "0.2"}, dir.path(), "c").wait(), 0)
      << testing::read_file(dir / "c.err");

  // but a folder of episode file names whose scenario.xml is the user's is not cera's
  const std::filesystem::path mine = dir / "mine";
  std::filesystem::create_directories(mine);
  own_scenario(mine, "scenario.xml");
  EXPECT_EQ(launch({"run", (mine / "scenario.xml").string(), "--out", mine.string()}, dir.path(), "d").wait(), 2);
  EXPECT_NE(testing::read_file(dir / "d.err").find("holds files that cera did not write ('scenario.xml')"), std::string::npos);
}

// Two runs at once into one folder: in 2 of 3 trials the folder that looked complete mixed one
// model's metrics.json with the other's scenario.xml. One holds the folder; the other exits 2.
// In real time, so that the two surely overlap: in lockstep without a trace, 3 s of episode
// took about 50 ms, and now and then the first had ended before the second began (both exit 0).
TEST(EpisodeFolder, TwoRunsAtOnceIntoOneFolderCannotMix) {
  testing::TempDir dir;
  const std::filesystem::path ep = dir / "ep";
  const auto run = [&](const std::string& name, const std::string& model) {
    return launch({"run", own_scenario(dir.path(), name + ".xml", model, 3.0).string(), "--mode", "realtime", "--out", ep.string()},
                  dir.path(), name);
  };
  const Process a = run("a", "null");
  const Process b = run("b", "frontier");
  const int code_a = a.wait(), code_b = b.wait();
  EXPECT_EQ(std::min(code_a, code_b), 0) << testing::read_file(a.err) << testing::read_file(b.err);
  EXPECT_EQ(std::max(code_a, code_b), 2);
  const std::filesystem::path refused_err = code_a == 2 ? a.err : b.err;
  EXPECT_EQ(testing::read_file(refused_err),
            ep.string() + ": another cera run is writing into this folder (choose another --out, or wait for it to end)\n");
  const std::string model = code_a == 0 ? "null" : "frontier";
  EXPECT_EQ(nlohmann::json::parse(testing::read_file(ep / "metrics.json"))["model"], model);
  EXPECT_NE(testing::read_file(ep / "scenario.xml").find("<model name=\"" + model + "\""), std::string::npos);
}

// A bad setting found only once the world is loaded (the sonar period against its timestep) was
// found after the old episode had been cleared away (exit 3): every check now runs first.
TEST(EpisodeFolder, ChecksThatNeedTheWorldRunBeforeTheFolderIsTouched) {
  testing::TempDir dir;
  const std::filesystem::path scenario = own_scenario(dir.path());
  const std::filesystem::path keep = dir / "out/keep";
  ASSERT_EQ(launch({"run", scenario.string(), "--out", keep.string(), "--duration", "0.2"}, dir.path(), "a").wait(), 0);
  const auto before = folder_contents(keep);
  const Process p = launch({"run", scenario.string(), "--out", keep.string(), "--set", "robot.sonar.period_ms=3"}, dir.path(), "b");
  EXPECT_EQ(p.wait(), 2);
  EXPECT_EQ(testing::read_file(p.err),
            "--set robot.sonar.period_ms: robot.sonar.period_ms: expected a multiple of the world's physics timestep "
            "(2 ms), got 3\n");
  EXPECT_EQ(folder_contents(keep), before);
}

// --out naming a file, a read-only folder or a name longer than the system allows: one line and
// exit 2 (it was a raw "filesystem error" line and exit 3).
TEST(EpisodeFolder, AnOutThatCannotBeAFolderIsBadInput) {
  testing::TempDir dir;
  const std::filesystem::path scenario = own_scenario(dir.path());
  testing::write_file(dir / "a_file", "x");
  const std::string too_long = (dir / std::string(300, 'a')).string();
  struct Case {
    std::string out, err;
  };
  for (const Case& c : {Case{(dir / "a_file").string(), (dir / "a_file").string() + ": not a folder (--out expects a folder for the episode's files)\n"},
                        Case{(dir / "a_file/ep").string(), (dir / "a_file/ep").string() + ": cannot use the path: Not a directory (--out)\n"},
                        Case{too_long, too_long + ": cannot use the path: File name too long (--out)\n"}}) {
    const Process p = launch({"run", scenario.string(), "--out", c.out}, dir.path());
    EXPECT_EQ(p.wait(), 2) << c.out;
    EXPECT_EQ(testing::read_file(p.err), c.err);
  }
}

TEST(EpisodeFolder, AReadOnlyFolderIsBadInput) {
  testing::TempDir dir;
  const std::filesystem::path scenario = own_scenario(dir.path());
  const std::filesystem::path locked = dir / "locked";
  std::filesystem::create_directories(locked);
  std::filesystem::permissions(locked, std::filesystem::perms::owner_read | std::filesystem::perms::owner_exec |
                                           std::filesystem::perms::group_read | std::filesystem::perms::group_exec |
                                           std::filesystem::perms::others_read | std::filesystem::perms::others_exec);
  std::vector<std::string> args{"run", scenario.string(), "--out", locked.string()};
  Process p;
  if (geteuid() == 0) {
    // root writes anywhere: run as nobody, as a user would be
    if (!std::filesystem::exists("/usr/bin/setpriv")) GTEST_SKIP() << "SKIPPED: running as root and no setpriv to drop to nobody";
    // nobody must reach the scenario's world in the checkout (a clone inside mktemp -d's 0700
    // folder it cannot): else the run ends on the world's path before it looks at --out
    for (std::filesystem::path p = testing::source_dir(); p != p.parent_path(); p = p.parent_path()) {
      struct stat st {};
      if (::stat(p.c_str(), &st) == 0 && (st.st_mode & S_IXOTH) == 0) {
        GTEST_SKIP() << "SKIPPED: nobody cannot enter " << p << ", which holds the checkout";
      }
    }
    args.insert(args.begin(), {"--reuid=65534", "--regid=65534", "--clear-groups", CERA_BINARY});
    p = testing::start_program("/usr/bin/setpriv", args, dir / "cera.out", dir / "cera.err");
  } else {
    p = launch(args, dir.path());
  }
  EXPECT_EQ(p.wait(), 2);
  EXPECT_EQ(testing::read_file(p.err), locked.string() + ": cannot write in the folder: Permission denied (--out)\n");
}

}  // namespace
}  // namespace experiments

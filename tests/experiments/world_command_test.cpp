// `cera world generate`: the floor plan pair it writes, and bad arguments as exit code 2 with
// one line and nothing written.
#include <sstream>

#include <gtest/gtest.h>

#include "experiments/cli.hpp"
#include "experiments_test_support.hpp"
#include "robots/map_world.hpp"

namespace experiments {
namespace {

using testing::CliRun;

CliRun run(const std::vector<std::string>& args) { return testing::run_cli_captured(args); }

std::size_t lines(const std::string& text) { return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n')); }

TEST(WorldCommand, GenerateWritesAFloorPlanThatLoads) {
  testing::TempDir dir;
  const CliRun r = run({"world", "generate", (dir / "plans/office.yaml").string(), "--width-m", "16", "--height-m=12",
                        "--seed", "4", "--speckle", "0.01"});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_EQ(lines(r.out), 1u);
  EXPECT_NE(r.out.find("office.yaml, office.png: 16 m x 12 m, seed 4, speckle 0.01: "), std::string::npos) << r.out;
  const robots::OccupancyMap map = robots::read_occupancy_map(dir / "plans/office.yaml");
  EXPECT_EQ(map.width, 320);
  EXPECT_EQ(map.height, 240);
  EXPECT_EQ(map.image_path, dir / "plans/office.png");
  EXPECT_TRUE(map.start_pose.has_value());

  // the defaults, and the same bytes for the same seed
  EXPECT_EQ(run({"world", "generate", (dir / "a.yaml").string()}).code, 0);
  EXPECT_EQ(run({"world", "generate", (dir / "b.yaml").string(), "--seed", "1"}).code, 0);
  EXPECT_EQ(robots::read_occupancy_map(dir / "a.yaml").width, 400);
  EXPECT_EQ(testing::read_file(dir / "a.png"), testing::read_file(dir / "b.png"));
}

TEST(WorldCommand, BadArgumentsExitWithOneLineAndWriteNothing) {
  testing::TempDir dir;
  const std::string out = (dir / "plan.yaml").string();
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"world"}, "cera: world: expected a subcommand (generate)"},
      {{"world", "make", out}, "cera: world: unknown subcommand 'make' (expected generate)"},
      {{"world", "generate"}, "cera: world generate: expected the output file OUT.yaml"},
      {{"world", "generate", (dir / "plan.png").string()}, "expected a file name ending in .yaml"},
      {{"world", "generate", out, "other.yaml"}, "cera: world generate: more than one output given"},
      {{"world", "generate", out, "--width-m", "5"}, "cera: --width-m: expected a number in [8, 200], got '5'"},
      {{"world", "generate", out, "--height-m=abc"}, "cera: --height-m: expected a number in [8, 200], got 'abc'"},
      {{"world", "generate", out, "--speckle", "1.5"}, "cera: --speckle: expected a number in [0, 1], got '1.5'"},
      {{"world", "generate", out, "--seed", "-1"}, "cera: --seed: expected a non-negative integer"},
      {{"world", "generate", out, "--seed"}, "cera: --seed: expected a value"},
      {{"world", "generate", out, "--scale", "2"}, "cera: world generate: unknown option '--scale'"},
      {{"world", "generate", dir.path().string() + "/"}, "expected a file name ending in .yaml"},
      {{"world", "generate", out, "--width-m", "100", "--height-m", "60", "--speckle", "0.5"},
       "cera: speckle: a 100 m x 60 m building with speckle 0.5 makes"},
  };
  for (const auto& [args, message] : cases) {
    const CliRun r = run(args);
    EXPECT_EQ(r.code, 2) << message;
    EXPECT_EQ(r.out, "");
    EXPECT_EQ(lines(r.err), 1u) << r.err;
    EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
  }
  EXPECT_TRUE(std::filesystem::is_empty(dir.path()));
}

TEST(WorldCommand, AnUnwritableFolderExitsWithThreeAndLeavesNoFile) {
  testing::TempDir dir;
  testing::write_file(dir / "file", "x");
  const CliRun r = run({"world", "generate", (dir / "file/plan.yaml").string()});
  EXPECT_EQ(r.code, 3);
  EXPECT_EQ(lines(r.err), 1u) << r.err;
  EXPECT_NE(r.err.find("cannot make the folder"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace experiments

// The command lines of `cera sweep` and `cera compare` (src/experiments/src/cli.cpp).
#include <gtest/gtest.h>

#include "experiments/cli.hpp"

namespace experiments {
namespace {

std::string usage_error(const std::vector<std::string>& args) {
  try {
    parse_command_line(args);
  } catch (const UsageError& e) {
    return e.what();
  }
  return "";
}

TEST(SweepCommandLine, TakesTheSweepFileJobsShardAndResume) {
  const CommandLine c = parse_command_line({"sweep", "s.xml", "-j", "4", "--shard", "2/3", "--resume", "--out", "dir"});
  EXPECT_EQ(c.command, CommandLine::Command::sweep);
  EXPECT_EQ(c.sweep_file, std::filesystem::path("s.xml"));
  EXPECT_EQ(c.jobs, 4);
  EXPECT_EQ(c.shard_index, 2u);
  EXPECT_EQ(c.shard_count, 3u);
  EXPECT_TRUE(c.resume);
  EXPECT_EQ(c.out_dir, std::filesystem::path("dir"));
  EXPECT_EQ(parse_command_line({"sweep", "s.xml", "-j3"}).jobs, 3);
  EXPECT_EQ(parse_command_line({"sweep", "s.xml", "--jobs=2"}).jobs, 2);
  EXPECT_EQ(parse_command_line({"sweep", "--merge", "dir"}).merge_dir, std::filesystem::path("dir"));
}

TEST(SweepCommandLine, RejectsWhatASweepDoesNotTake) {
  EXPECT_EQ(usage_error({"sweep"}), "sweep: expected a sweep file (or --merge DIR)");
  EXPECT_EQ(usage_error({"sweep", "a.xml", "b.xml"}), "sweep: more than one sweep file given ('a.xml', 'b.xml')");
  EXPECT_EQ(usage_error({"sweep", "a.xml", "-j", "0"}).rfind("-j: expected ", 0), 0u);
  EXPECT_EQ(usage_error({"sweep", "a.xml", "-j"}), "-j: expected a value");
  EXPECT_EQ(usage_error({"sweep", "a.xml", "--shard", "1-2"}), "--shard: expected K/N with 1 <= K <= N, got '1-2'");
  EXPECT_EQ(usage_error({"sweep", "--merge", "d", "--resume"}), "sweep --merge DIR takes no sweep file and no other option");
  EXPECT_EQ(usage_error({"sweep", "a.xml", "--merge", "d"}), "sweep --merge DIR takes no sweep file and no other option");
  EXPECT_EQ(usage_error({"sweep", "a.xml", "--seed", "3"}), "sweep: unknown option '--seed'");
  EXPECT_EQ(usage_error({"sweep", "a.xml", "--models", "null"}), "sweep: unknown option '--models'");
  EXPECT_EQ(usage_error({"run", "-j", "2"}), "run: unknown option '-j'");
  EXPECT_EQ(usage_error({"run", "--resume"}), "run: unknown option '--resume'");
}

TEST(CompareCommandLine, TakesModelsSeedsJobsAndEpisodeFlags) {
  const CommandLine c = parse_command_line(
      {"compare", "maze", "--models", "null,frontier", "--seeds", "1-3,9", "-j", "2", "--duration", "30", "--no-video"});
  EXPECT_EQ(c.command, CommandLine::Command::compare);
  EXPECT_EQ(c.scenario, "maze");
  EXPECT_EQ(c.models, (std::vector<std::string>{"null", "frontier"}));
  EXPECT_EQ(c.seeds, (std::vector<std::uint64_t>{1, 2, 3, 9}));
  EXPECT_EQ(c.jobs, 2);
  ASSERT_EQ(c.overrides.size(), 2u);
  EXPECT_EQ(c.overrides[0].path, "run.duration_s");
  EXPECT_EQ(c.overrides[1].path, "video.enabled");
}

TEST(CompareCommandLine, RejectsTheSeedAndModelFlagsAndBadLists) {
  EXPECT_EQ(usage_error({"compare", "--seed", "3"}), "compare: unknown option '--seed'");
  EXPECT_EQ(usage_error({"compare", "--model", "null"}), "compare: unknown option '--model'");
  EXPECT_EQ(usage_error({"compare", "--set", "model.name=null"}), "compare: --set model.name is not allowed (use --seeds and --models)");
  EXPECT_EQ(usage_error({"compare", "--models", "null,,frontier"}), "--models: expected model names separated by commas, got 'null,,frontier'");
  EXPECT_EQ(usage_error({"compare", "--seeds", "3-1"}), "--seeds: '3-1': the range '3-1' goes down");
  EXPECT_EQ(usage_error({"compare", "--shard", "1/2"}), "compare: unknown option '--shard'");
}

}  // namespace
}  // namespace experiments

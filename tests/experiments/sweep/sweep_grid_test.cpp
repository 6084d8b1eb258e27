// The grid (src/experiments/src/sweep_grid.cpp): episode order, folder names, the episodes'
// command lines and shards.
#include <set>

#include <gtest/gtest.h>

#include "sweep_test_support.hpp"

namespace experiments {
namespace {

Sweep two_by_three(std::vector<std::uint64_t> seeds = {1, 2}) {
  Sweep s;
  s.name = "grid";
  s.scenario = "/base/short.xml";
  s.seeds = std::move(seeds);
  s.fixed = {{"run.duration_s", "5", "sweep.xml:3"}};
  s.varied = {{"noise.sonar.range_sd_m", {"0", "0.05"}, "sweep.xml:4"},
              {"model.name", {"null", "curiosity", "frontier"}, "sweep.xml:5"}};
  return s;
}

TEST(SweepGrid, TheFirstVariedParameterIsOutermostAndSeedsInnermost) {
  const std::vector<SweepEpisode> e = expand_grid(two_by_three());
  ASSERT_EQ(e.size(), 12u);
  EXPECT_EQ(e[0].values, (std::vector<std::string>{"0", "null"}));
  EXPECT_EQ(e[0].seed, 1u);
  EXPECT_EQ(e[1].values, (std::vector<std::string>{"0", "null"}));
  EXPECT_EQ(e[1].seed, 2u);
  EXPECT_EQ(e[2].values, (std::vector<std::string>{"0", "curiosity"}));
  EXPECT_EQ(e[6].values, (std::vector<std::string>{"0.05", "null"}));
  EXPECT_EQ(e[11].values, (std::vector<std::string>{"0.05", "frontier"}));
  EXPECT_EQ(e[11].seed, 2u);
  for (std::size_t i = 0; i < e.size(); ++i) {
    EXPECT_EQ(e[i].index, i);
    EXPECT_EQ(e[i].condition, i / 2);
  }
}

TEST(SweepGrid, FolderNamesAreUniqueSortableAndSayTheCondition) {
  const std::vector<SweepEpisode> e = expand_grid(two_by_three());
  EXPECT_EQ(e[0].folder, "00_noise.sonar.range_sd_m=0_model.name=null_seed1");
  EXPECT_EQ(e[11].folder, "11_noise.sonar.range_sd_m=0.05_model.name=frontier_seed2");
  std::set<std::string> names;
  for (const SweepEpisode& x : e) names.insert(x.folder);
  EXPECT_EQ(names.size(), e.size());
  EXPECT_EQ(*names.begin(), e.front().folder);  // sorted names are grid order
  EXPECT_EQ(*names.rbegin(), e.back().folder);
}

TEST(SweepGrid, FolderNamesKeepOnlySafeCharacters) {
  Sweep s;
  s.scenario = "/base/short.xml";
  s.seeds = {3};
  s.varied = {{"noise.sonar.dead", {"0 3"}, ""}, {"world.mjcf", {"/some/where/office.xml"}, ""}};
  EXPECT_EQ(expand_grid(s)[0].folder, "0_noise.sonar.dead=0_3_world.mjcf=office_seed3");
}

TEST(SweepGrid, WithoutVariedParametersThereIsOneConditionOfEverySeed) {
  Sweep s;
  s.scenario = "/base/short.xml";
  s.seeds = {5, 6, 7};
  const std::vector<SweepEpisode> e = expand_grid(s);
  ASSERT_EQ(e.size(), 3u);
  EXPECT_EQ(e[2].folder, "2_seed7");
  EXPECT_EQ(e[2].condition, 0u);
}

TEST(SweepGrid, AnEpisodeRunsTheBaseScenarioWithItsSettingsThenItsValuesThenItsSeed) {
  const Sweep s = two_by_three();
  const SweepEpisode e = expand_grid(s)[3];
  EXPECT_EQ(run_arguments(s, e, "/out/ep"),
            (std::vector<std::string>{"run", "/base/short.xml", "--out", "/out/ep", "--set", "run.duration_s=5", "--set",
                                      "noise.sonar.range_sd_m=0", "--set", "model.name=curiosity", "--seed", "2"}));
}

TEST(SweepGrid, ShardsPartitionTheEpisodes) {
  const std::vector<SweepEpisode> e = expand_grid(two_by_three({1, 2, 3}));  // 18 episodes
  std::vector<int> owners(e.size(), 0);
  for (std::size_t k = 1; k <= 4; ++k) {
    const Shard shard = parse_shard(std::to_string(k) + "/4");
    std::size_t mine = 0;
    for (const SweepEpisode& x : e) {
      if (shard.contains(x)) {
        ++owners[x.index];
        ++mine;
      }
    }
    EXPECT_GE(mine, 4u);
    EXPECT_LE(mine, 5u);
  }
  for (int o : owners) EXPECT_EQ(o, 1);
}

TEST(SweepGrid, ShardTextIsKOfN) {
  EXPECT_EQ(parse_shard("2/5").index, 2u);
  EXPECT_EQ(parse_shard("2/5").count, 5u);
  for (const char* bad : {"0/3", "4/3", "3", "1/0", "a/b", "1/2x", "/2", "1/"}) {
    EXPECT_THROW(parse_shard(bad), std::invalid_argument) << bad;
  }
}

}  // namespace
}  // namespace experiments

// `cera trace` and `cera export` on a real episode: the reflex scenario, shortened, in which the
// robot is pushed into a wall at t = 2 s and the bump reflex answers.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <sstream>

#include "experiments/cli.hpp"
#include "experiments/episode.hpp"
#include "experiments_test_support.hpp"
#include "tracing/trace_reader.hpp"

namespace experiments {
namespace {

using testing::CliRun;
CliRun cera(const std::vector<std::string>& args) { return testing::run_cli_captured(args); }

std::vector<nlohmann::json> trace_lines(const std::filesystem::path& dir) {
  std::vector<nlohmann::json> lines;
  std::istringstream in(testing::read_trace(dir));
  for (std::string l; std::getline(in, l);) lines.push_back(nlohmann::json::parse(l));
  return lines;
}

class TraceCommands : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new testing::TempDir("TraceCommands");
    Scenario s = load_scenario(testing::source_dir() / "scenarios/regression/reflex_bump.xml");
    set_parameter(s, "run.duration_s", "3.5", "test");
    EpisodeOptions o;
    o.out_dir = dir_->path();
    ASSERT_EQ(run_episode(s, o).status, EpisodeStatus::completed);
    lines_ = new std::vector<nlohmann::json>(trace_lines(dir_->path()));
  }
  static void TearDownTestSuite() {
    delete lines_;
    delete dir_;
  }
  static std::string dir() { return dir_->path().string(); }
  static inline testing::TempDir* dir_ = nullptr;
  static inline std::vector<nlohmann::json>* lines_ = nullptr;
};

TEST_F(TraceCommands, WhyOnTheBumpReflexsEvasiveBehaviorReachesTheBumpersRawItems) {
  std::optional<std::uint64_t> evade;
  for (const nlohmann::json& j : *lines_) {
    if (j["ev"] == "post" && j["type"] == "simple_behavior" && j["data"]["kind"] == "evade_bump") {
      evade = j["id"].get<std::uint64_t>();
      break;
    }
  }
  ASSERT_TRUE(evade) << "the episode has no evasive behavior";
  const CliRun r = cera({"trace", dir(), "--why", std::to_string(*evade)});
  ASSERT_EQ(r.code, 0) << r.err;
  std::istringstream tree(r.out);
  std::string first;
  std::getline(tree, first);
  EXPECT_TRUE(first.starts_with(std::to_string(*evade) + " simple_behavior in physical by bump_reflex, t = ")) << r.out;
  // down through the bumper's processors to its raw contacts, indented below
  std::size_t raw_bumper = 0;
  for (std::string l; std::getline(tree, l);) {
    EXPECT_TRUE(l.starts_with("  ")) << l;
    if (l.find(" raw_bumper_contact in physical by sensory_motor_services") != std::string::npos && l.ends_with("(raw)")) ++raw_bumper;
  }
  EXPECT_GT(raw_bumper, 0u) << r.out;
  EXPECT_NE(r.out.find("bumper_single_percept"), std::string::npos) << r.out;
}

TEST_F(TraceCommands, AtShowsTheRecordedWinnerAmongTheCandidates) {
  // the physical workspace's competition at t = 3 s, as the trace recorded it
  const nlohmann::json* record = nullptr;
  for (const nlohmann::json& j : *lines_) {
    if (j["ev"] == "competition" && j["ws"] == "physical" && j["t"] == 3000) record = &j;
  }
  ASSERT_TRUE(record);
  ASSERT_FALSE((*record)["winners"].empty());
  const CliRun r = cera({"trace", dir(), "--at", "3"});
  ASSERT_EQ(r.code, 0) << r.err;
  const std::size_t at = r.out.find("physical at t = 3.000 s: threshold ");
  ASSERT_NE(at, std::string::npos) << r.out;
  EXPECT_NE(r.out.find("mission at t = 3.000 s"), std::string::npos) << r.out;
  const std::string physical = r.out.substr(at, r.out.find("mission at") > at ? r.out.find("mission at") - at : std::string::npos);
  const std::string winner = std::to_string((*record)["winners"][0].get<std::uint64_t>());
  // the winner among its type's candidates, marked, and first among the winners
  bool listed = false;
  for (const auto& [type, entry] : (*record)["candidates"].items()) {
    for (const nlohmann::json& c : entry["best"]) {
      if (std::to_string(c[0].get<std::uint64_t>()) != winner) continue;
      listed = true;
      std::ostringstream activation;
      activation << c[1].get<double>();
      EXPECT_NE(physical.find(" " + winner + " " + activation.str() + "*"), std::string::npos) << physical;
      EXPECT_NE(physical.find("winners: " + winner + " (" + type + ", "), std::string::npos) << physical;
    }
  }
  EXPECT_TRUE(listed) << "the winner is not among the recorded candidates";
}

TEST_F(TraceCommands, TypePrintsTheMatchingLinesOfTheTimeRangeAsJsonLines) {
  const CliRun r = cera({"trace", dir(), "--type", "raw_bumper_contact", "--from", "1.9", "--to", "3.2"});
  ASSERT_EQ(r.code, 0) << r.err;
  std::vector<std::string> want;
  for (const nlohmann::json& j : *lines_) {
    if (j["ev"] == "post" && j["type"] == "raw_bumper_contact" && j["t"] >= 1900 && j["t"] <= 3200) want.push_back(j.dump());
  }
  ASSERT_FALSE(want.empty());
  std::vector<std::string> got;
  std::istringstream in(r.out);
  for (std::string l; std::getline(in, l);) got.push_back(nlohmann::json::parse(l).dump());
  EXPECT_EQ(got, want);
  // an event name works as well
  const CliRun wins = cera({"trace", dir(), "--type", "win", "--to", "0.5"});
  ASSERT_EQ(wins.code, 0) << wins.err;
  EXPECT_NE(wins.out.find("\"ev\":\"win\""), std::string::npos);
  EXPECT_EQ(wins.out.find("\"ev\":\"post\""), std::string::npos);
}

TEST_F(TraceCommands, ExportWritesAnMcapFileAndCountsItsMessages) {
  testing::TempDir out;
  const CliRun r = cera({"export", dir(), "--mcap", (out / "episode.mcap").string()});
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string file = testing::read_file(out / "episode.mcap");
  const std::string magic = "\x89MCAP0\r\n";
  EXPECT_TRUE(file.starts_with(magic));
  EXPECT_TRUE(file.ends_with(magic));
  EXPECT_NE(r.out.find("/robot/bumpers "), std::string::npos) << r.out;
  EXPECT_FALSE(std::filesystem::exists(out / "episode.tmp.mcap"));
}

TEST(TraceCommandsBadInput, ATruncatedTraceIsOneLineAndExitCode2) {
  testing::TempDir dir;
  Scenario s = testing::parse("<scenario name=\"t\"><world mjcf=\"../models/mjcf/worlds/office.xml\"/>"
                              "<run duration_s=\"3\" mode=\"lockstep\"/><video enabled=\"false\"/></scenario>");
  EpisodeOptions o;
  o.out_dir = dir.path();
  ASSERT_EQ(run_episode(s, o).status, EpisodeStatus::completed);
  const std::filesystem::path zst = dir / "trace.jsonl.zst";
  std::filesystem::resize_file(zst, std::filesystem::file_size(zst) / 2);
  for (const std::vector<std::string>& args : {std::vector<std::string>{"trace", dir.path().string(), "--at", "1"},
                                               std::vector<std::string>{"export", dir.path().string(), "--mcap", (dir / "x.mcap").string()}}) {
    const CliRun r = cera(args);
    EXPECT_EQ(r.code, 2) << args[0];
    EXPECT_TRUE(r.err.starts_with("cera: " + zst.string() + ": truncated: ")) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_TRUE(r.out.empty());
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "x.mcap"));
  EXPECT_FALSE(std::filesystem::exists(dir / "x.tmp.mcap"));

  std::filesystem::remove(dir / "trace.index.json");
  const CliRun r = cera({"trace", dir.path().string(), "--why", "1"});
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(r.err.starts_with("cera: " + (dir / "trace.index.json").string() + ": cannot open")) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}

TEST(TraceCommandsBadInput, BadArgumentsAreUsageErrors) {
  for (const std::vector<std::string>& args : {std::vector<std::string>{"trace"}, {"trace", "d"}, {"trace", "d", "--at", "x"},
                                               {"trace", "d", "--at", "1", "--why", "2"}, {"trace", "d", "--why", "-3"},
                                               {"trace", "d", "--from", "1"}, {"trace", "d", "--type"}, {"export", "d"},
                                               {"export", "--mcap", "x"}, {"trace", "d", "e", "--at", "1"},
                                               {"trace", "d", "--type", "win", "--from", "2", "--to", "1"}}) {
    const CliRun r = cera(args);
    EXPECT_EQ(r.code, 2) << args.size();
    EXPECT_TRUE(r.err.starts_with("cera: ")) << r.err;
    EXPECT_NE(r.err.find("usage: cera "), std::string::npos) << r.err;
  }
  const CliRun missing = cera({"trace", "/nonexistent-episode", "--at", "1"});
  EXPECT_EQ(missing.code, 2);
  EXPECT_EQ(missing.err, "cera: /nonexistent-episode/trace.index.json: cannot open (the trace's index; `cera run` writes it beside the trace)\n");
}

}  // namespace
}  // namespace experiments

// The `cera` command line: parsing, flags overriding the scenario, the default output folder,
// `cera models`, and bad input as exit code 2 with a one-line message.
#include <algorithm>
#include <sstream>

#include <gtest/gtest.h>

#include "experiments/cli.hpp"
#include "experiments/episode.hpp"
#include "experiments_test_support.hpp"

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

using testing::CliRun;

CliRun run(const std::vector<std::string>& args) { return testing::run_cli_captured(args); }

TEST(CommandLine, RunWithoutAScenarioUsesTheDefaultOne) {
  const CommandLine c = parse_command_line({"run"});
  EXPECT_EQ(c.command, CommandLine::Command::run);
  EXPECT_FALSE(c.scenario.has_value());
  EXPECT_EQ(scenario_file(c), default_scenario_path());
  const Scenario s = scenario_for(c);
  EXPECT_EQ(s.model, "curiosity");
  EXPECT_EQ(s.duration_s, 300.0);
  EXPECT_EQ(default_out_dir(s, "/base"), "/base/results/default-curiosity-seed1");
}

TEST(CommandLine, FlagsOverrideTheScenarioInOrder) {
  const CommandLine c = parse_command_line({"run", default_scenario_path().string(), "--seed", "7", "--duration=20",
                                            "--model", "null", "--mode", "fast", "--workers", "2", "--no-video",
                                            "--trace", "commands", "--set", "noise.sonar.range_sd_m=0.03", "--set",
                                            "run.seed=8", "--out", "/tmp/x"});
  EXPECT_EQ(c.out_dir, std::filesystem::path("/tmp/x"));
  const Scenario s = scenario_for(c);
  EXPECT_EQ(s.seed, 8u);  // the later --set wins
  EXPECT_EQ(s.duration_s, 20.0);
  EXPECT_EQ(s.model, "null");
  EXPECT_EQ(s.mode, robots::LoopMode::fast);
  EXPECT_EQ(s.workers, 2);
  EXPECT_FALSE(s.video.enabled);
  EXPECT_EQ(s.trace, TraceLevel::commands);
  EXPECT_EQ(s.noise.sonar.range_sd_m, 0.03);
  EXPECT_EQ(s.where("model.name"), "--model");
  EXPECT_EQ(default_out_dir(s, "/b"), "/b/results/default-null-seed8");
}

TEST(CommandLine, ABuiltInScenarioCanBeNamed) {
  const CommandLine c = parse_command_line({"run", "maze"});
  EXPECT_EQ(scenario_file(c), builtin_scenarios_dir() / "maze.xml");
  EXPECT_EQ(testing::scenario_error([&] { scenario_file(parse_command_line({"run", "atlantis"})); }),
            "atlantis: no such scenario file (nor a built-in scenario of that name)");
}

TEST(CommandLine, BadUsageIsAOneLineError) {
  EXPECT_EQ(usage_error({}), "no command given (expected run, sweep, compare, trace, export, world, models or help)");
  EXPECT_EQ(usage_error({"fly"}), "unknown command 'fly' (expected run, sweep, compare, trace, export, world, models or help)");
  EXPECT_EQ(usage_error({"run", "--seed"}), "--seed: expected a value");
  EXPECT_EQ(usage_error({"run", "--speed", "3"}), "run: unknown option '--speed'");
  EXPECT_EQ(usage_error({"run", "a.xml", "b.xml"}), "run: more than one scenario given ('a.xml', 'b.xml')");
  EXPECT_EQ(usage_error({"run", "--set", "seed"}), "--set: expected PATH=VALUE, got 'seed'");
  EXPECT_EQ(usage_error({"run", "--no-video=1"}), "--no-video takes no value");
  EXPECT_EQ(usage_error({"models", "x"}), "models: unexpected argument 'x'");
}

TEST(Cli, BadFlagsExitWithCodeTwo) {
  const CliRun r = run({"run", "--frobnicate"});
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err.substr(0, r.err.find('\n')), "cera: run: unknown option '--frobnicate'");
}

TEST(Cli, BadFlagValuesExitWithCodeTwoNamingTheFlag) {
  const CliRun r = run({"run", "--seed", "minus-one"});
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "--seed: run.seed: expected a non-negative integer below 2^64, got 'minus-one'\n");
  const CliRun m = run({"run", "--model", "hal"});
  EXPECT_EQ(m.code, 2);
  EXPECT_EQ(m.err, "--model: model.name: unknown cognitive model 'hal' (known: curiosity, frontier, null, random)\n");
}

TEST(Cli, BadScenarioFilesExitWithCodeTwoNamingFileAndLine) {
  testing::TempDir dir;
  testing::write_file(dir / "bad.xml", "<scenario>\n  <world mjcf=\"nowhere.xml\"/>\n</scenario>\n");
  const CliRun r = run({"run", (dir / "bad.xml").string(), "--out", (dir / "out").string()});
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, (dir / "bad.xml").string() + ":2: world.mjcf: no such file '" + (dir / "nowhere.xml").string() + "'\n");
  EXPECT_FALSE(std::filesystem::exists(dir / "out"));  // nothing is written for bad input
}

TEST(Cli, ModelsListsEveryModelWithItsDescription) {
  const CliRun r = run({"models"});
  EXPECT_EQ(r.code, 0);
  for (const cera::ModelInfo* m : cera::ModelRegistry::builtin().list()) {
    EXPECT_NE(r.out.find(m->name), std::string::npos) << m->name;
    EXPECT_NE(r.out.find(m->description), std::string::npos) << m->description;
  }
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), static_cast<long>(cera::ModelRegistry::builtin().list().size()));
}

TEST(Cli, HelpListsTheParameterPaths) {
  const CliRun r = run({"help"});
  EXPECT_EQ(r.code, 0);
  EXPECT_EQ(r.out.rfind("usage: cera run", 0), 0u);
  for (const std::string& path : parameter_paths()) EXPECT_NE(r.out.find("  " + path + "\n"), std::string::npos) << path;
  EXPECT_EQ(run({"run", "--help"}).out, r.out);
}

}  // namespace
}  // namespace experiments

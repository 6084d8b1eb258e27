// The `cera` command line: parsing, flags overriding the scenario, the default output folder,
// `cera models`, and bad input as exit code 2 with a one-line message.
#include <algorithm>
#include <set>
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
  EXPECT_TRUE(c.report);
  EXPECT_FALSE(parse_command_line({"run", "--no-report"}).report);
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
  // a model named by its file: by the file's stem and its class, no path in the folder's name
  Scenario python = s;
  python.model = "python:/x/y/wanderlust.py:Wanderlust";
  EXPECT_EQ(default_out_dir(python, "/b"), "/b/results/default-wanderlust.Wanderlust-seed8");
  EXPECT_EQ(model_label("python:Wanderlust"), "python.Wanderlust");
}

TEST(CommandLine, ABuiltInScenarioCanBeNamed) {
  const CommandLine c = parse_command_line({"run", "maze"});
  EXPECT_EQ(scenario_file(c), builtin_scenarios_dir() / "maze.xml");
  EXPECT_EQ(testing::scenario_error([&] { scenario_file(parse_command_line({"run", "atlantis"})); }),
            "atlantis: no such scenario file (nor a built-in scenario of that name)");
}

TEST(CommandLine, BadUsageIsAOneLineError) {
  EXPECT_EQ(usage_error({}), "no command given (expected run, sweep, compare, trace, export, report, world, models or help)");
  EXPECT_EQ(usage_error({"fly"}), "unknown command 'fly' (expected run, sweep, compare, trace, export, report, world, models or help)");
  EXPECT_EQ(usage_error({"run", "--seed"}), "--seed: expected a value");
  EXPECT_EQ(usage_error({"run", "--speed", "3"}), "run: unknown option '--speed'");
  EXPECT_EQ(usage_error({"run", "a.xml", "b.xml"}), "run: more than one scenario given ('a.xml', 'b.xml')");
  EXPECT_EQ(usage_error({"run", "--set", "seed"}), "--set: expected PATH=VALUE, got 'seed'");
  EXPECT_EQ(usage_error({"run", "--no-video=1"}), "--no-video takes no value");
  EXPECT_EQ(usage_error({"run", "--no-report=1"}), "--no-report takes no value");
  EXPECT_EQ(usage_error({"compare", "--no-report"}), "compare: unknown option '--no-report'");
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
  EXPECT_EQ(m.err, "--model: model.name: unknown cognitive model 'hal' (known: " + testing::known_models() + ")\n");
}

TEST(Cli, BadScenarioFilesExitWithCodeTwoNamingFileAndLine) {
  testing::TempDir dir;
  testing::write_file(dir / "bad.xml", "<scenario>\n  <world mjcf=\"nowhere.xml\"/>\n</scenario>\n");
  const CliRun r = run({"run", (dir / "bad.xml").string(), "--out", (dir / "out").string()});
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, (dir / "bad.xml").string() + ":2: world.mjcf: no such file '" + (dir / "nowhere.xml").string() + "'\n");
  EXPECT_FALSE(std::filesystem::exists(dir / "out"));  // nothing is written for bad input
}

// Settings checked against each other, or too large for the robot's map, said in the robots
// module's words ("SonarConfig.max_range") or as a model_error deep in the episode
// ("cannot create std::vector larger than max_size()"); each is bad input at its setting.
TEST(Cli, RobotSettingsAreRefusedUpFrontInTheScenariosWords) {
  testing::TempDir dir;
  testing::write_file(dir / "s.xml", "<scenario>\n  <world mjcf=\"" + testing::world_file("office").string() +
                                         "\"/>\n  <robot>\n    <sonar min_range_m=\"0.5\"/>\n  </robot>\n</scenario>\n");
  const std::string s = (dir / "s.xml").string();
  struct Case {
    std::vector<std::string> set;
    std::string err;
  };
  const Case cases[] = {
      {{"robot.sonar.max_range_m=0.3"},
       "--set robot.sonar.max_range_m: robot.sonar.max_range_m: expected a number > robot.sonar.min_range_m (0.5), got 0.3\n"},
      {{}, ""},
      {{"robot.sonar.max_incidence_deg=0"},
       "--set robot.sonar.max_incidence_deg: robot.sonar.max_incidence_deg: expected a number in (0, 90], got '0'\n"},
      {{"noise.odometry.left_scale_error=1e15"},
       "--set noise.odometry.left_scale_error: noise.odometry.left_scale_error: expected a number in (-1, 1), got '1e15'\n"},
      {{"noise.odometry.slip_sd_per_sqrt_rad=2"},
       "--set noise.odometry.slip_sd_per_sqrt_rad: noise.odometry.slip_sd_per_sqrt_rad: expected a number in [0, 1], got '2'\n"},
  };
  for (const Case& c : cases) {
    std::vector<std::string> args{"run", s, "--out", (dir / "out").string(), "--duration", "0.05", "--no-video"};
    for (const std::string& set : c.set) args.insert(args.end(), {"--set", set});
    const CliRun r = run(args);
    EXPECT_EQ(r.code, c.err.empty() ? 0 : 2) << r.err;
    if (!c.err.empty()) {
      EXPECT_EQ(r.err, c.err);
    }
  }
  // a min_range at or past the default max_range is blamed on min_range's line
  testing::write_file(dir / "m.xml", "<scenario>\n  <world mjcf=\"" + testing::world_file("office").string() +
                                         "\"/>\n  <robot><sonar\n min_range_m=\"6\"/></robot>\n</scenario>\n");
  const CliRun m = run({"run", (dir / "m.xml").string(), "--out", (dir / "out2").string()});
  EXPECT_EQ(m.code, 2);
  EXPECT_EQ(m.err, (dir / "m.xml").string() + ":4: robot.sonar.min_range_m: expected a number < robot.sonar.max_range_m (5), got 6\n");
}

// `--out --no-video` took the flag for the folder's name.
TEST(CommandLine, AFlagIsNoFlagsValue) {
  EXPECT_EQ(usage_error({"run", "--out", "--no-video"}), "--out: expected a value, got the option '--no-video'");
  EXPECT_EQ(usage_error({"sweep", "s.xml", "--out", "--resume"}), "--out: expected a value, got the option '--resume'");
  EXPECT_EQ(usage_error({"run", "--set", "--seed=2"}), "--set: expected a value, got the option '--seed=2'");
  EXPECT_EQ(parse_command_line({"run", "--out=--odd"}).out_dir, std::filesystem::path("--odd"));  // said so on purpose
  EXPECT_EQ(parse_command_line({"run", "--set", "noise.sonar.bias_m=-0.1"}).overrides.at(0).value, "-0.1");
}

// A scenario file named with spaces or non-ASCII letters was named "scenario": runs of different
// files collided in results/scenario-<model>-seed<N>/.
TEST(Cli, FileNamesThatAreNoScenarioNamesGiveDistinctOnes) {
  testing::TempDir dir;
  std::set<std::filesystem::path> folders;
  for (const std::string name : {"my run.xml", "my_run.xml", "caf\xc3\xa9.xml", "caf\xc3\xa8.xml", "\xce\xb1\xce\xb2.xml"}) {
    testing::write_file(dir / name, "<scenario><world mjcf=\"" + testing::world_file("office").string() + "\"/></scenario>");
    const Scenario s = load_scenario(dir / name);
    folders.insert(default_out_dir(s, dir.path()));
    EXPECT_NO_THROW(parse_scenario(to_xml(s), "resolved.xml", dir.path())) << s.name;  // a name the schema takes
  }
  EXPECT_EQ(folders.size(), 5u);
  EXPECT_EQ(load_scenario(dir / "my_run.xml").name, "my_run");  // a plain name stays as it is
  EXPECT_EQ(load_scenario(dir / "my run.xml").name.rfind("my_run-", 0), 0u);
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

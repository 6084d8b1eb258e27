// Whole episodes through the public API (label "episode"): the folder's files, lockstep
// determinism (repeated runs, 1, 2 and 4 CRANIUM workers, video on and off), and the ways an
// episode can end (model error, interruption, divergence).
#include <algorithm>
#include <chrono>
#include <thread>
#include <atomic>
#include <functional>
#include <limits>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include "experiments/episode.hpp"
#include "experiments/output_files.hpp"
#include "experiments_test_support.hpp"
#include "robots/building_generator.hpp"
#include "robots/world.hpp"
#include "tracing/trace_reader.hpp"

namespace experiments {
namespace {

// Long enough for every layer to post and the robot to move a few metres (~2.7 m); whole
// episodes are the slowest tests under the sanitizers, and these tests run several each.
constexpr double kEpisodeSeconds = 10.0;

// A short lockstep episode in the office, no video unless asked.
Scenario short_office(double seconds = kEpisodeSeconds) {
  return testing::parse("<scenario name=\"short\">\n"
                        "  <world mjcf=\"../models/mjcf/worlds/office.xml\"/>\n"
                        "  <run duration_s=\"" + std::to_string(seconds) + "\" mode=\"lockstep\" seed=\"5\"/>\n"
                        "  <video enabled=\"false\" width=\"160\" height=\"120\" fps=\"5\"/>\n"
                        "</scenario>");
}

nlohmann::json metrics_of(const std::filesystem::path& dir) {
  return nlohmann::json::parse(testing::read_file(dir / "metrics.json"));
}

// metrics.json without what depends on the wall clock or on rendering.
std::string comparable_metrics(const std::filesystem::path& dir) {
  nlohmann::json j = metrics_of(dir);
  j.erase("wall_time_s");
  j.erase("video");
  return j.dump(1);
}

std::vector<std::string> files_in(const std::filesystem::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

bool is_png(const std::filesystem::path& p) { return testing::read_file(p).rfind("\x89PNG\r\n\x1a\n", 0) == 0; }

// One lockstep episode of the short office scenario into `dir`, changed by `change`.
EpisodeResult run_short(const std::filesystem::path& dir, const std::function<void(Scenario&)>& change = {}) {
  Scenario s = short_office();
  if (change) change(s);
  EpisodeOptions o;
  o.out_dir = dir;
  return run_episode(s, o);
}

TEST(LockstepEpisode, WritesEveryOutputAndNoTemporaryFile) {
  testing::TempDir dir;
  const EpisodeResult r = run_short(dir.path());
  EXPECT_EQ(r.status, EpisodeStatus::completed);
  EXPECT_EQ(r.out_dir, dir.path());
  EXPECT_EQ(files_in(dir.path()), (std::vector<std::string>{".cera-episode", "coverage.csv", "coverage.png", "map.png", "map_error.png", "metrics.json",
                                                            "scenario.xml", "trace.index.json", "trace.jsonl.zst"}));
  EXPECT_TRUE(is_png(dir / "map.png"));
  EXPECT_TRUE(is_png(dir / "map_error.png"));
  EXPECT_TRUE(is_png(dir / "coverage.png"));

  // metrics: present and sane
  const nlohmann::json m = metrics_of(dir.path());
  EXPECT_EQ(m["status"], "completed");
  EXPECT_EQ(m["seed"], 5);
  EXPECT_EQ(m["model"], "curiosity");
  EXPECT_EQ(m["world"], "office");
  EXPECT_EQ(m["mode"], "lockstep");
  EXPECT_EQ(m["sim_time_s"], kEpisodeSeconds);
  EXPECT_GT(m["wall_time_s"].get<double>(), 0.0);
  EXPECT_EQ(m["steps"], static_cast<int>(kEpisodeSeconds * 500));  // 2 ms physics steps
  EXPECT_EQ(m["cycles"], static_cast<int>(kEpisodeSeconds * 100));  // a CERA cycle every 10 ms
  EXPECT_GT(m["reachable_area_m2"].get<double>(), 50.0);   // the office's free floor, 12 m x 9 m less walls
  EXPECT_LT(m["reachable_area_m2"].get<double>(), 108.0);
  const double coverage = m["coverage_final"];
  EXPECT_GT(coverage, 0.0);
  EXPECT_LE(coverage, 1.0);
  EXPECT_TRUE(m["time_to_coverage_s"].contains("0.5"));
  EXPECT_TRUE(m["time_to_coverage_s"].contains("0.8"));
  EXPECT_GT(m["path_length_m"].get<double>(), 0.5);
  EXPECT_LT(m["path_length_m"].get<double>(), 1.2 * kEpisodeSeconds);  // never faster than the motors allow
  EXPECT_GE(m["bumper_events"].get<int>(), 0);
  EXPECT_GE(m["bump_max_duration_s"].get<double>(), 0.0);
  for (const char* k : {"p50", "p99", "max", "count"}) EXPECT_TRUE(m["reflex_latency_ms"].contains(k)) << k;
  EXPECT_EQ(m["reflex_latency_ms"]["count"].get<int>() > 0, m["bumper_events"].get<int>() > 0);
  if (!m["reflex_latency_ms"]["max"].is_null()) {
    EXPECT_LT(m["reflex_latency_ms"]["max"].get<double>(), 10.0);  // within a cycle
  }
  // the map against the ground truth, and dead reckoning (no odometry noise here: small)
  EXPECT_GT(m["map_accuracy"].get<double>(), 0.8);
  EXPECT_LE(m["map_accuracy"].get<double>(), 1.0);
  EXPECT_GE(m["map_false_free_m2"].get<double>(), 0.0);
  EXPECT_LT(m["map_false_free_m2"].get<double>(), 1.0);
  EXPECT_GE(m["map_false_occupied_m2"].get<double>(), 0.0);
  EXPECT_LE(m["odometry_error_m"]["final"].get<double>(), m["odometry_error_m"]["max"].get<double>());
  EXPECT_LT(m["odometry_error_m"]["max"].get<double>(), 0.2);
  for (const char* k : {"p50", "p99", "max", "count"}) EXPECT_TRUE(m["avoidance_latency_ms"].contains(k)) << k;
  EXPECT_GT(m["counts"]["core_cycles"].get<int>(), 7.5 * kEpisodeSeconds);  // 10 per second
  EXPECT_GT(m["counts"]["physical"]["posted"].get<int>(), 1000);
  EXPECT_GT(m["counts"]["mission"]["posted"].get<int>(), 10);
  EXPECT_GT(m["counts"]["motor_commands"].get<int>(), 0);
  EXPECT_EQ(m["video"]["enabled"], false);
  EXPECT_TRUE(m["video_error"].is_null());
  EXPECT_EQ(r.metrics.coverage_final, coverage);

  // coverage.csv: a row per simulated second and one at the end
  std::istringstream csv(testing::read_file(dir / "coverage.csv"));
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line, "time_s,coverage");
  std::vector<std::pair<double, double>> rows;
  while (std::getline(csv, line)) {
    const std::size_t comma = line.find(',');
    ASSERT_NE(comma, std::string::npos) << line;
    rows.emplace_back(std::stod(line.substr(0, comma)), std::stod(line.substr(comma + 1)));
  }
  ASSERT_EQ(rows.size(), static_cast<std::size_t>(kEpisodeSeconds) + 1);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    EXPECT_EQ(rows[i].first, static_cast<double>(i));
    EXPECT_GE(rows[i].second, 0.0);
    EXPECT_LE(rows[i].second, 1.0);
  }
  EXPECT_EQ(rows.back().second, coverage);
  EXPECT_GT(rows.back().second, rows.front().second);

  // the trace: one JSON object per line, from all three layers and the episode's own lines
  // (ground truth, map), within the episode
  std::istringstream trace(testing::read_trace(dir.path()));
  std::size_t lines = 0;
  std::int64_t last_t = 0;
  std::set<std::string> workspaces;
  while (std::getline(trace, line)) {
    const nlohmann::json j = nlohmann::json::parse(line);
    ASSERT_TRUE(j.is_object());
    last_t = std::max<std::int64_t>(last_t, j["t"]);
    workspaces.insert(j["ws"].get<std::string>());
    ++lines;
  }
  EXPECT_GT(lines, 1000u);
  EXPECT_EQ(workspaces, (std::set<std::string>{"core", "episode", "mission", "physical"}));
  EXPECT_LE(last_t, static_cast<std::int64_t>(kEpisodeSeconds * 1000));

  // scenario.xml: resolved, and it reads back to itself
  const Scenario written = load_scenario(dir / "scenario.xml");
  ASSERT_TRUE(written.start.has_value());
  EXPECT_EQ(to_xml(written), testing::read_file(dir / "scenario.xml"));
  EXPECT_EQ(written.seed, 5u);
  EXPECT_EQ(written.duration_s, kEpisodeSeconds);
  EXPECT_EQ(written.world_file, std::filesystem::weakly_canonical(testing::world_file("office")));
}

TEST(LockstepEpisode, IsAPureFunctionOfTheScenarioWhateverTheWorkerCount) {
  testing::TempDir dir;
  run_short(dir / "first");  // 1 worker, the default
  run_short(dir / "again");
  for (const char* workers : {"2", "4"}) {
    run_short(dir / workers, [&](Scenario& s) { set_parameter(s, "cranium.workers", workers, "test"); });
  }
  const std::string trace = testing::read_trace(dir / "first");
  EXPECT_EQ(trace, testing::read_trace(dir / "again"));
  EXPECT_EQ(comparable_metrics(dir / "first"), comparable_metrics(dir / "again"));
  EXPECT_EQ(testing::read_file(dir / "first/coverage.csv"), testing::read_file(dir / "again/coverage.csv"));
  for (const int workers : {2, 4}) {
    const std::filesystem::path run = dir / std::to_string(workers);
    EXPECT_EQ(trace, testing::read_trace(run)) << workers << " workers";
    EXPECT_EQ(testing::read_file(dir / "first/coverage.csv"), testing::read_file(run / "coverage.csv")) << workers;
    nlohmann::json m = metrics_of(run);
    EXPECT_EQ(m["workers"], workers);
    m["workers"] = 1;
    m.erase("wall_time_s");
    m.erase("video");
    EXPECT_EQ(m.dump(1), comparable_metrics(dir / "first")) << workers << " workers";
  }
}

TEST(LockstepEpisode, TheCompressedTraceDecompressesToThePlainTraceOfTheSameEpisode) {
  testing::TempDir dir;
  const auto run = [&](const std::string& name, const std::string& format) {
    Scenario s = short_office(4);
    set_parameter(s, "trace.format", format, "test");
    EpisodeOptions o;
    o.out_dir = dir / name;
    ASSERT_EQ(run_episode(s, o).status, EpisodeStatus::completed);
  };
  run("zst", "jsonl.zst");
  run("plain", "jsonl");
  const std::string plain = testing::read_file(dir / "plain/trace.jsonl");
  ASSERT_GT(plain.size(), 100000u);
  EXPECT_EQ(testing::read_trace(dir / "zst"), plain);
  EXPECT_LT(std::filesystem::file_size(dir / "zst/trace.jsonl.zst"), plain.size() / 5);
  EXPECT_EQ(files_in(dir / "plain"), (std::vector<std::string>{".cera-episode", "coverage.csv", "coverage.png", "map.png", "map_error.png", "metrics.json",
                                                              "scenario.xml", "trace.index.json", "trace.jsonl"}));
  // the same frames over the same lines; only where they are in the file differs
  const tracing::TraceReader zst(dir / "zst"), raw(dir / "plain");
  ASSERT_EQ(zst.index().frames.size(), raw.index().frames.size());
  EXPECT_GE(zst.index().frames.size(), 2u);
  for (std::size_t i = 0; i < zst.index().frames.size(); ++i) {
    EXPECT_EQ(zst.index().frames[i].t_first, raw.index().frames[i].t_first);
    EXPECT_EQ(zst.index().frames[i].lines, raw.index().frames[i].lines);
    EXPECT_EQ(*zst.frame(i), *raw.frame(i));
  }
}

TEST(LockstepEpisode, ARandomStartIsDrawnFromTheSeedAndRecordedAndStaysAPureFunction) {
  testing::TempDir dir;
  const auto random_start = [](std::uint64_t seed, int workers) {
    return [=](Scenario& s) {
      set_parameter(s, "start.random", "true", "test");
      set_parameter(s, "run.seed", std::to_string(seed), "test");
      set_parameter(s, "cranium.workers", std::to_string(workers), "test");
    };
  };
  run_short(dir / "seed1", random_start(1, 1));
  run_short(dir / "seed1_again", random_start(1, 2));
  run_short(dir / "seed2", random_start(2, 1));
  const Scenario one = load_scenario(dir / "seed1/scenario.xml");
  const Scenario again = load_scenario(dir / "seed1_again/scenario.xml");
  const Scenario two = load_scenario(dir / "seed2/scenario.xml");
  ASSERT_TRUE(one.start && again.start && two.start);
  EXPECT_FALSE(one.start_settings.random);  // scenario.xml gives the pose drawn: it reruns as it ran
  EXPECT_NE(testing::read_file(dir / "seed1/scenario.xml").find("drawn at random"), std::string::npos);
  EXPECT_EQ(one.start->x, again.start->x);
  EXPECT_EQ(one.start->y, again.start->y);
  EXPECT_EQ(one.start->theta, again.start->theta);
  EXPECT_TRUE(one.start->x != two.start->x || one.start->y != two.start->y);
  EXPECT_NE(one.start->theta, two.start->theta);
  const std::string trace = testing::read_trace(dir / "seed1");
  EXPECT_EQ(trace, testing::read_trace(dir / "seed1_again"));  // 1 and 2 workers
  EXPECT_NE(trace, testing::read_trace(dir / "seed2"));
  // the drawn pose is in the office's free space, clear of the walls
  const nlohmann::json m = metrics_of(dir / "seed2");
  EXPECT_EQ(m["status"], "completed");
  EXPECT_GT(m["reachable_area_m2"].get<double>(), 50.0);
}

TEST(LockstepEpisode, VideoOnOrOffChangesNoMetricAndNoTraceLine) {
  testing::TempDir dir;
  run_short(dir / "without");
  run_short(dir / "with", [](Scenario& s) { set_parameter(s, "video.enabled", "true", "test"); });
  EXPECT_EQ(comparable_metrics(dir / "without"), comparable_metrics(dir / "with"));
  EXPECT_EQ(testing::read_trace(dir / "without"), testing::read_trace(dir / "with"));
  EXPECT_EQ(files_in(dir / "with"), (std::vector<std::string>{".cera-episode", "coverage.csv", "coverage.png", "map.png", "map_error.png", "metrics.json",
                                                             "scenario.xml", "trace.index.json", "trace.jsonl.zst", "video.mp4"}));
  EXPECT_GT(std::filesystem::file_size(dir / "with/video.mp4"), 1000u);
  const nlohmann::json v = metrics_of(dir / "with");
  EXPECT_EQ(v["video"]["enabled"], true);
  EXPECT_EQ(v["video"]["written"], true);
  // frames at t = 0, 1/fps, ..., the end: 5 fps of simulated time
  EXPECT_EQ(v["video"]["frames"], static_cast<int>(kEpisodeSeconds * 5) + 1);
  EXPECT_EQ(v["video"]["dropped"], 0);
}

TEST(LockstepEpisode, AGeneratedWorldIsMadeFromItsSettingsAndWrittenIntoTheFolder) {
  testing::TempDir dir;
  const auto generated = [](Scenario& s) {
    set_parameter(s, "world.generate.seed", "3", "test");
    set_parameter(s, "world.generate.width_m", "12", "test");
    set_parameter(s, "world.generate.height_m", "10", "test");
    set_parameter(s, "world.generate.speckle", "0.01", "test");
    set_parameter(s, "run.duration_s", "2", "test");
    set_parameter(s, "trace.level", "none", "test");
  };
  const EpisodeResult r = run_short(dir.path(), generated);
  EXPECT_EQ(r.status, EpisodeStatus::completed);
  EXPECT_EQ(files_in(dir.path()), (std::vector<std::string>{".cera-episode", "building.png", "building.yaml", "coverage.csv", "coverage.png",
                                                            "map.png", "map_error.png", "metrics.json", "scenario.xml"}));
  const nlohmann::json m = metrics_of(dir.path());
  EXPECT_EQ(m["world"], "building");

  // the files hold the building the episode ran in, and its start
  robots::BuildingSpec spec;
  spec.seed = 3;
  spec.width_m = 12;
  spec.height_m = 10;
  spec.speckle = 0.01;
  const robots::BuildingPlan plan = robots::generate_building(spec);
  const robots::OccupancyMap map = robots::read_occupancy_map(dir / "building.yaml");
  EXPECT_EQ(map.cells, plan.map.cells);
  const Scenario written = load_scenario(dir / "scenario.xml");
  EXPECT_EQ(written.world_format, WorldFormat::generated);
  EXPECT_EQ(written.building.seed, 3u);
  EXPECT_EQ(written.building.speckle, 0.01);
  ASSERT_TRUE(written.start.has_value());
  EXPECT_EQ(written.start->x, plan.start.x);
  const robots::World world = robots::World::from_map_yaml(dir / "building.yaml");
  EXPECT_NEAR(m["reachable_area_m2"].get<double>(), world.ground_truth(plan.start).reachable_area(), 1e-9);

  // rerun from its scenario.xml: the same episode
  EpisodeOptions o;
  o.out_dir = dir / "again";
  run_episode(written, o);
  EXPECT_EQ(comparable_metrics(dir.path()), comparable_metrics(dir / "again"));
  EXPECT_EQ(testing::read_file(dir / "building.png"), testing::read_file(dir / "again/building.png"));
}

TEST(LockstepEpisode, ABadBuildingIsBadInputAndWritesNothing) {
  testing::TempDir dir;
  Scenario s = short_office();
  set_parameter(s, "world.generate.width_m", "12", "test.xml:9");
  s.building.width_m = 5;  // past what the file's reader lets through
  EpisodeOptions o;
  o.out_dir = dir / "out";
  EXPECT_EQ(testing::scenario_error([&] { run_episode(s, o); }),
            "test.xml:9: world.generate.width_m: expected metres in [8, 200], got 5");
  EXPECT_FALSE(std::filesystem::exists(dir / "out"));
}

// --- free-running modes ----------------------------------------------------------------

TEST(FreeRunningEpisode, FastModeRunsCeraBesideThePhysicsOnAThreadPool) {
  Scenario s = short_office(3);
  set_parameter(s, "run.mode", "fast", "test");
  set_parameter(s, "cranium.workers", "2", "test");
  testing::TempDir dir;
  EpisodeOptions o;
  o.out_dir = dir.path();
  const EpisodeResult r = run_episode(s, o);
  ASSERT_EQ(r.status, EpisodeStatus::completed) << r.metrics.message;
  EXPECT_EQ(r.metrics.mode, "fast");
  EXPECT_EQ(r.metrics.sim_time_s, 3.0);
  EXPECT_EQ(r.metrics.steps, 1500u);
  EXPECT_GT(r.metrics.cycles, 0u);
  EXPECT_LE(r.metrics.cycles, 300u);  // at most one per frame; CERA skips frames it is too slow for
  EXPECT_EQ(r.metrics.cycles_due, 300u);  // one frame every 10 ms of 3 s
  EXPECT_GT(r.metrics.counts->physical.posted, 0u);
  EXPECT_EQ(files_in(dir.path()), (std::vector<std::string>{".cera-episode", "coverage.csv", "coverage.png", "map.png", "map_error.png", "metrics.json",
                                                            "scenario.xml", "trace.index.json", "trace.jsonl.zst"}));
}

// With 2 workers fast mode ran 111 of 500 cycles and said nothing. The cycles due are in
// metrics.json, and fewer than 90% of them run is a warning. A model whose every step takes 5 ms
// cannot keep up with unpaced physics that offers a frame every 10 simulated ms.
class SlowModel final : public cera::CognitiveModel {
 public:
  explicit SlowModel(cera::ModelContext&) {}
  cera::CoreCommands step(const cera::CoreInput&) override {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    return {};
  }
};

TEST(FreeRunningEpisode, FastModeSaysHowManyOfTheCyclesDueRan) {
  cera::ModelRegistry models;
  models.add<SlowModel>("slow", "5 ms a step");
  Scenario s = parse_scenario("<scenario name=\"slow\">\n  <world mjcf=\"../models/mjcf/worlds/office.xml\"/>\n"
                              "  <model name=\"slow\" period_ms=\"10\"/>\n  <run duration_s=\"2\" mode=\"fast\"/>\n"
                              "  <cranium workers=\"2\"/>\n  <video enabled=\"false\"/>\n  <trace level=\"none\"/>\n</scenario>",
                              "slow.xml", testing::source_dir() / "scenarios", models);
  testing::TempDir dir;
  EpisodeOptions o;
  o.out_dir = dir.path();
  o.models = &models;
  const EpisodeResult r = run_episode(s, o);
  ASSERT_EQ(r.status, EpisodeStatus::completed) << r.metrics.message;
  EXPECT_EQ(r.metrics.cycles_due, 200u);
  ASSERT_LT(r.metrics.cycles, 180u);
  const nlohmann::json m = metrics_of(dir.path());
  EXPECT_EQ(m["cycles_due"], 200);
  const std::string expected = "CERA ran " + std::to_string(r.metrics.cycles) + " of the 200 cycles due (";
  ASSERT_FALSE(m["warnings"].empty());
  EXPECT_EQ(m["warnings"].back().get<std::string>().rfind(expected, 0), 0u) << m["warnings"].dump();

  // lockstep runs every cycle due, and warns of nothing
  set_parameter(s, "run.mode", "lockstep", "test", {}, models);
  set_parameter(s, "run.duration_s", "0.5", "test", {}, models);
  const EpisodeResult all = run_episode(s, o);
  EXPECT_EQ(all.metrics.cycles, 50u);
  EXPECT_EQ(all.metrics.cycles_due, 50u);
  EXPECT_TRUE(all.metrics.warnings.empty());
}

TEST(FreeRunningEpisode, RealtimeModeIsPacedByTheWallClock) {
  Scenario s = short_office(1);
  set_parameter(s, "run.mode", "realtime", "test");
  set_parameter(s, "run.realtime_factor", "2", "test");
  testing::TempDir dir;
  EpisodeOptions o;
  o.out_dir = dir.path();
  const EpisodeResult r = run_episode(s, o);
  ASSERT_EQ(r.status, EpisodeStatus::completed) << r.metrics.message;
  EXPECT_EQ(r.metrics.sim_time_s, 1.0);
  EXPECT_GE(r.metrics.wall_time_s, 0.5);  // 1 s of simulated time at twice real time
}

// --- how episodes end ---------------------------------------------------------------------

// Throws from its `throw_at`-th step.
class ThrowingModel final : public cera::CognitiveModel {
 public:
  explicit ThrowingModel(cera::ModelContext& ctx) : throw_at_(static_cast<int>(ctx.params.get("throw_at", 10))) {}
  cera::CoreCommands step(const cera::CoreInput&) override {
    if (++steps_ >= throw_at_) throw std::runtime_error("the model gave up");
    return {};
  }

 private:
  int throw_at_;
  int steps_ = 0;
};

TEST(EpisodeRunner, AThrowingModelEndsTheEpisodeAsAModelErrorWithItsMessage) {
  cera::ModelRegistry models;
  models.add<ThrowingModel>("thrower", "throws");
  const Scenario s = parse_scenario("<scenario name=\"t\">\n  <world mjcf=\"../models/mjcf/worlds/office.xml\"/>\n"
                                    "  <model name=\"thrower\" period_ms=\"100\"><params throw_at=\"5\"/></model>\n"
                                    "  <run duration_s=\"10\"/>\n  <video enabled=\"false\"/>\n</scenario>",
                                    "t.xml", testing::source_dir() / "scenarios", models);
  testing::TempDir dir;
  EpisodeOptions o;
  o.out_dir = dir.path();
  o.models = &models;
  const EpisodeResult r = run_episode(s, o);
  EXPECT_EQ(r.status, EpisodeStatus::model_error);
  EXPECT_EQ(exit_code(r.status), 3);
  const nlohmann::json m = metrics_of(dir.path());
  EXPECT_EQ(m["status"], "model_error");
  EXPECT_EQ(m["message"], "the model gave up");
  EXPECT_LT(m["sim_time_s"].get<double>(), 1.0);  // the 5th core step is at 0.4 s
  EXPECT_TRUE(std::filesystem::exists(dir / "map.png"));
  EXPECT_TRUE(std::filesystem::exists(dir / "trace.jsonl.zst"));
}

TEST(EpisodeRunner, AStopRequestInterruptsTheEpisodeAndKeepsTheDataSoFar) {
  std::atomic<bool> stop{false};
  testing::TempDir dir;
  EpisodeOptions o;
  o.out_dir = dir.path();
  o.stop = &stop;
  o.before_run = [&](robots::PhysicsLoop& loop) { loop.schedule(3000, [&](robots::Simulation&) { stop = true; }); };
  const EpisodeResult r = run_episode(short_office(60), o);
  EXPECT_EQ(r.status, EpisodeStatus::interrupted);
  const nlohmann::json m = metrics_of(dir.path());
  EXPECT_EQ(m["status"], "interrupted");
  EXPECT_NEAR(m["sim_time_s"].get<double>(), 3.0, 0.02);
  EXPECT_EQ(m["message"], "stop requested at t = 3 s");
  const std::string csv = testing::read_file(dir / "coverage.csv");
  // header, t = 0..2, the end (the cycle at t = 3 s saw the request and stopped)
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 3 + 1) << csv;
  EXPECT_FALSE(m["counts"].is_null());
}

TEST(EpisodeRunner, DivergingPhysicsEndsTheEpisodeAsDiverged) {
  testing::TempDir dir;
  EpisodeOptions o;
  o.out_dir = dir.path();
  o.before_run = [](robots::PhysicsLoop& loop) {
    loop.schedule(500, [](robots::Simulation& sim) { sim.mutable_data()->qvel[0] = std::numeric_limits<double>::infinity(); });
  };
  const EpisodeResult r = run_episode(short_office(5), o);
  EXPECT_EQ(r.status, EpisodeStatus::diverged);
  const nlohmann::json m = metrics_of(dir.path());
  EXPECT_EQ(m["status"], "diverged");
  EXPECT_NE(m["message"].get<std::string>().find("mjWARN_BADQVEL"), std::string::npos) << m["message"];
  EXPECT_EQ(m["sim_time_s"], 0.5);
  // the trace up to that point is kept: the last cycle before the bad step is in it
  const std::string trace = testing::read_trace(dir.path());
  EXPECT_NE(trace.find("{\"t\":490,"), std::string::npos);
  EXPECT_EQ(trace.find("{\"t\":510,"), std::string::npos);
  EXPECT_TRUE(std::filesystem::exists(dir / "coverage.csv"));
}

TEST(EpisodeRunner, BumpsAreCountedAndTheirReflexLatencyMeasured) {
  // the robot starts in the corridor facing its north wall and is pushed into it
  Scenario s = short_office(4);
  set_parameter(s, "start.x", "1.5", "test");
  set_parameter(s, "start.y", "0.3", "test");
  set_parameter(s, "start.theta", "1.5707963267948966", "test");
  testing::TempDir dir;
  EpisodeOptions o;
  o.out_dir = dir.path();
  o.before_run = [](robots::PhysicsLoop& loop) {
    loop.schedule(1000, [](robots::Simulation& sim) { sim.push(0.0, 400.0, 400); });
  };
  const EpisodeResult r = run_episode(s, o);
  ASSERT_EQ(r.status, EpisodeStatus::completed) << r.metrics.message;
  const EpisodeMetrics& m = r.metrics;
  EXPECT_GE(m.bumper_events, 1);
  EXPECT_GT(m.bump_max_duration_s, 0.0);
  ASSERT_GE(m.reflex_latency.count, 1u);
  EXPECT_GE(*m.reflex_latency.max_ms, 0.0);
  EXPECT_LT(*m.reflex_latency.max_ms, 10.0);  // the reflex closes inside the physical layer, within a cycle
  EXPECT_LE(*m.reflex_latency.p50_ms, *m.reflex_latency.p99_ms);
  EXPECT_GE(m.counts->evasive_behaviors, 1u);
}

TEST(EpisodeRunner, AnEarlierEpisodesFilesAreNotLeftBehind) {
  testing::TempDir dir;
  testing::write_file(dir / ".cera-episode", "an episode folder\n");  // as an earlier run left it
  testing::write_file(dir / "metrics.json", "{\"status\":\"completed\",\"old\":true}");
  testing::write_file(dir / "video.mp4", "old video");
  testing::write_file(dir / "metrics.tmp.json", "half");
  testing::write_file(dir / "notes.txt", "the user's");
  EpisodeOptions o;
  o.out_dir = dir.path();
  run_episode(short_office(1), o);
  EXPECT_FALSE(metrics_of(dir.path()).contains("old"));
  EXPECT_FALSE(std::filesystem::exists(dir / "video.mp4"));
  EXPECT_FALSE(std::filesystem::exists(dir / "metrics.tmp.json"));
  EXPECT_EQ(testing::read_file(dir / "notes.txt"), "the user's");
}

// Trace level none writes no trace at all (an empty .zst is not even a valid zstd file), and the
// trace an earlier episode left in the folder goes too.
TEST(EpisodeRunner, AtTraceLevelNoneNoTraceFileIsWritten) {
  testing::TempDir dir;
  run_short(dir.path(), [](Scenario& s) { s.duration_s = 1; });
  ASSERT_TRUE(std::filesystem::exists(dir / "trace.jsonl.zst"));
  const EpisodeResult r = run_short(dir.path(), [](Scenario& s) {
    s.duration_s = 1;
    s.trace = TraceLevel::none;
  });
  EXPECT_EQ(r.status, EpisodeStatus::completed);
  EXPECT_EQ(files_in(dir.path()), (std::vector<std::string>{".cera-episode", "coverage.csv", "coverage.png", "map.png",
                                                            "map_error.png", "metrics.json", "scenario.xml"}));
}

TEST(EpisodeRunner, BadInputThrowsBeforeAnythingIsWritten) {
  testing::TempDir dir;
  Scenario s = short_office(1);
  set_parameter(s, "start.x", "6.05", "--set start.x");  // inside the east wall
  EpisodeOptions o;
  o.out_dir = dir / "out";
  EXPECT_THROW(run_episode(s, o), ScenarioError);
  EXPECT_FALSE(std::filesystem::exists(dir / "out"));
}

}  // namespace
}  // namespace experiments

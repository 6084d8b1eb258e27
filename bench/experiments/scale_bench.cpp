// scale_bench: does an episode's cost grow with the building? Generated buildings (world.generate)
// of about 100, 400 and 1600 m2 of reachable floor, and the 1600 m2 one with speckle, explored
// by each model for the same simulated time without video; every episode is a `cera run`
// process (as a sweep runs it), timed from its start to its exit, its peak RSS from wait4().
//
//   scale_bench [--runs N] [--video-runs N] [--duration S] [--models A,B] [--cera PATH[,PATH]] [--only LABEL,...]
//
// Each building is written as a floor plan (robots::write_building: the bytes world.generate
// makes) and run as <world map=...>, so that a cera from before world.generate runs it too:
// with two programs (--cera NEW,OLD) every episode runs with each in turn, and the second's
// figures are printed beside the first's with their ratio (side by side in one run). Targets
// are judged on the first.
//
// First, the physics alone in each building: robots::Simulation::step() (MuJoCo, the sonar
// cones, bumpers, odometry) for 20000 steps, the robot circling at its start; CPU microseconds
// a step of this thread.
//
// Defaults: 3 runs, 300 s, frontier and curiosity, the cera of this build. Runs are
// interleaved (every building and model once, then again) so that the machine's load falls on
// all alike. Prints each episode, then per building and model the median wall seconds per
// simulated second and the lines `scale ratio 1600/100 (MODEL): R` (and the same for the
// speckled building, and in CPU seconds).
//
// Beside them, in the same interleaved runs, the default scenario as `cera run` has it (the
// office world, its trace): "office" without video for each model, and "video" with its default
// video (curiosity); --video-runs 0 leaves the video episodes out. Last, each of issue 16's
// targets beside its figure.
#include <fcntl.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "robots/building_generator.hpp"
#include "robots/map_world.hpp"
#include "robots/simulation.hpp"
#include "robots/world.hpp"

extern char** environ;

namespace {

struct Building {
  std::string label;  // "100", "400", "1600", "1600 speckled"; "office", "video": the default world
  double width_m, height_m, speckle;
  bool generated() const { return width_m > 0; }
};

// Sizes whose reachable floor (building seed 1) is about the label's m2.
const std::vector<Building> kBuildings = {
    {"100", 12.0, 10.0, 0.0},
    {"400", 22.5, 20.0, 0.0},
    {"1600", 45.0, 40.0, 0.0},
    {"1600 speckled", 45.0, 40.0, 0.01},
    {"office", 0.0, 0.0, 0.0},
};
const Building kVideo = {"video", 0.0, 0.0, 0.0};  // the default scenario with its video
const char* const kVideoModel = "curiosity";       // the default scenario's
const char* const kOther = " (second cera)";        // the label suffix of the second program's episodes

struct Options {
  int runs = 3;
  int video_runs = -1;  // -1: as many as runs
  double duration_s = 300.0;
  std::vector<std::string> models = {"frontier", "curiosity"};
  std::vector<std::string> ceras = {CERA_BINARY};
  std::vector<std::string> only;  // building labels; empty: all
};

std::vector<std::string> split(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument(arg + ": expected a value");
      return argv[++i];
    };
    if (arg == "--runs") {
      o.runs = std::stoi(value());
    } else if (arg == "--video-runs") {
      o.video_runs = std::stoi(value());
    } else if (arg == "--duration") {
      o.duration_s = std::stod(value());
    } else if (arg == "--models") {
      o.models = split(value());
    } else if (arg == "--cera") {
      o.ceras = split(value());
    } else if (arg == "--only") {
      o.only = split(value());
    } else {
      throw std::invalid_argument("unknown argument '" + arg + "' (expected --runs, --video-runs, --duration, --models, --cera, --only)");
    }
  }
  if (o.video_runs < 0) o.video_runs = o.runs;
  if (o.runs < 1 || o.video_runs > o.runs || !(o.duration_s > 0) || o.models.empty() || o.ceras.empty() ||
      o.ceras.size() > 2) {
    throw std::invalid_argument("expected runs >= 1, video runs in [0, runs], duration > 0, models, one or two programs");
  }
  return o;
}

std::string number(double v) {
  char text[64];
  std::snprintf(text, sizeof text, "%g", v);
  return text;
}

struct Episode {
  double wall_s = 0.0;
  double cpu_s = 0.0;  // user + system, all threads: less disturbed by a busy machine
  long max_rss_kb = 0;
  std::string status;
  bool failed = false;  // no episode: its times say nothing about the episode's cost
  double reachable_m2 = 0.0;
  double coverage = 0.0;  // explored fraction at the end: an episode stuck at its start is cheap
};

// The building's floor plan, written once into `work`.
std::filesystem::path plan_file(const Building& b, const std::filesystem::path& work) {
  const std::filesystem::path yaml = work / "plans" / (std::to_string(static_cast<int>(b.width_m * 10)) + "x" +
                                                       std::to_string(static_cast<int>(b.height_m * 10)) + "_" +
                                                       std::to_string(static_cast<int>(b.speckle * 1e4)) + ".yaml");
  if (!std::filesystem::exists(yaml)) {
    std::filesystem::create_directories(yaml.parent_path());
    robots::BuildingSpec spec;
    spec.width_m = b.width_m;
    spec.height_m = b.height_m;
    spec.speckle = b.speckle;
    robots::write_building(robots::generate_building(spec), spec, yaml);
  }
  return yaml;
}

// One `cera run` in its own process: its episode folder DIR/episode, what it printed in
// DIR/cera.log (beside the folder: cera refuses to write into a folder holding files not its own).
Episode run_episode(const Options& o, const std::string& cera, const Building& b, const std::string& model,
                    const std::filesystem::path& work, const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir);
  const std::filesystem::path out = dir / "episode";
  std::vector<std::string> args = {cera, "run", "--model", model, "--duration", number(o.duration_s), "--out", out.string()};
  if (b.label != kVideo.label) args.push_back("--no-video");
  if (b.generated()) {
    for (const std::string& a : {std::string("--trace"), std::string("none"), std::string("--set"),
                                 "world.map=" + plan_file(b, work).string()}) {
      args.push_back(a);
    }
  }
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t files;
  posix_spawn_file_actions_init(&files);
  const std::string log = (dir / "cera.log").string();
  posix_spawn_file_actions_addopen(&files, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&files, 1, 2);
  const auto start = std::chrono::steady_clock::now();
  pid_t pid = 0;
  const int error = posix_spawn(&pid, cera.c_str(), &files, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&files);
  if (error != 0) throw std::runtime_error(cera + ": cannot start: " + std::strerror(error));
  int status = 0;
  rusage usage{};
  if (wait4(pid, &status, 0, &usage) != pid) throw std::runtime_error("wait4 failed");
  Episode e;
  e.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  e.max_rss_kb = usage.ru_maxrss;
  e.cpu_s = static_cast<double>(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
            static_cast<double>(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec) / 1e6;
  try {
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) throw std::runtime_error("cera failed");
    std::ifstream in(out / "metrics.json");
    const nlohmann::json m = nlohmann::json::parse(in);
    e.status = m.at("status").get<std::string>();
    e.reachable_m2 = m.at("reachable_area_m2").get<double>();
    e.coverage = m.at("coverage_final").get<double>();
  } catch (const std::exception&) {
    e.failed = true;
    e.status = "FAILED (exit " + std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) + ", see " + log + ")";
  }
  return e;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : (v[n / 2 - 1] + v[n / 2]) / 2.0;
}

double thread_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// CPU microseconds per Simulation::step(), the robot circling (0.4 m/s, 0.8 rad/s) at its start.
double physics_us_per_step(const robots::World& world) {
  robots::Simulation sim(world, world.default_start());
  cera::MotorCommand circle;
  circle.v = 0.4;
  circle.w = 0.8;
  sim.set_motor_command(circle);
  constexpr int steps = 20000;
  const double start = thread_cpu_seconds();
  for (int i = 0; i < steps; ++i) sim.step();
  return 1e6 * (thread_cpu_seconds() - start) / steps;
}

std::string load_average() {
  std::ifstream in("/proc/loadavg");
  std::string one, five, fifteen;
  in >> one >> five >> fifteen;
  return one + " " + five + " " + fifteen;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  try {
    o = parse(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "scale_bench: %s\n", e.what());
    return 2;
  }
  const auto selected = [&](const std::string& label) {
    return o.only.empty() || std::find(o.only.begin(), o.only.end(), label) != o.only.end();
  };
  std::vector<Building> buildings;
  for (const Building& b : kBuildings) {
    if (selected(b.label)) buildings.push_back(b);
  }
  const bool video = o.video_runs > 0 && selected(kVideo.label);
  const std::filesystem::path work =
      std::filesystem::temp_directory_path() / ("scale_bench_" + std::to_string(getpid()));
  std::string programs = o.ceras[0];
  if (o.ceras.size() > 1) programs += " and, beside it, " + o.ceras[1];
  std::printf("scale_bench: %s s simulated, %d run(s) each (%d with video), %s; load average %s\n",
              number(o.duration_s).c_str(), o.runs, video ? o.video_runs : 0, programs.c_str(), load_average().c_str());
  for (const Building& b : buildings) {
    if (!b.generated()) continue;
    robots::BuildingSpec spec;
    spec.width_m = b.width_m;
    spec.height_m = b.height_m;
    spec.speckle = b.speckle;
    const robots::BuildingPlan plan = robots::generate_building(spec);
    const robots::World world = robots::World::from_occupancy_map(plan.map);
    std::printf("  building %-14s %s m x %s m, speckle %s, seed 1: %zu wall boxes; physics model %d geoms; "
                "Simulation::step %.1f us CPU\n",
                (b.label + ":").c_str(), number(b.width_m).c_str(), number(b.height_m).c_str(), number(b.speckle).c_str(),
                robots::merge_wall_pixels(plan.map).size(), world.physics_model()->ngeom, physics_us_per_step(world));
  }
  std::fflush(stdout);

  std::vector<std::pair<std::string, std::string>> order;  // (building, model) as first run
  std::map<std::pair<std::string, std::string>, std::vector<Episode>> results;
  int episode = 0;
  int failed = 0;
  // the second program's episodes go under the label with kOther appended
  const auto run_one = [&](int run, const Building& b, const std::string& model) {
    for (std::size_t c = 0; c < o.ceras.size(); ++c) {
      const std::string label = b.label + (c == 0 ? "" : kOther);
      const Episode e = run_episode(o, o.ceras[c], b, model, work, work / std::to_string(episode++));
      if (!results.contains({label, model})) order.emplace_back(label, model);
      results[{label, model}].push_back(e);
      failed += e.failed ? 1 : 0;
      std::printf("  run %d %-22s %-10s %7.2f s wall (%.4f per simulated s), %7.2f s CPU, RSS %6.1f MB, reachable %.0f m2, "
                  "explored %.3f, %s (load %s)\n",
                  run + 1, label.c_str(), model.c_str(), e.wall_s, e.wall_s / o.duration_s, e.cpu_s, e.max_rss_kb / 1024.0,
                  e.reachable_m2, e.coverage, e.status.c_str(), load_average().c_str());
      std::fflush(stdout);
    }
  };
  for (int run = 0; run < o.runs; ++run) {
    for (const Building& b : buildings) {
      for (const std::string& model : o.models) run_one(run, b, model);
    }
    if (video && run < o.video_runs) run_one(run, kVideo, kVideoModel);
  }

  if (failed > 0) {
    // A failed run's seconds are a start-up's, not an episode's: no medians, ratios or targets from them.
    std::fprintf(stderr, "scale_bench: %d of %d episodes failed; no figures printed; their logs are kept in %s\n", failed,
                 episode, work.c_str());
    return 1;
  }
  std::printf("median wall s per simulated s (of each one's runs), and CPU s per simulated s:\n");
  std::map<std::pair<std::string, std::string>, double> per_sim_s, cpu_per_sim_s, wall_s;
  for (const auto& key : order) {
    std::vector<double> wall, cpu;
    for (const Episode& e : results[key]) {
      wall.push_back(e.wall_s / o.duration_s);
      cpu.push_back(e.cpu_s / o.duration_s);
    }
    per_sim_s[key] = median(wall);
    cpu_per_sim_s[key] = median(cpu);
    wall_s[key] = median(wall) * o.duration_s;
    std::printf("  %-22s %-10s %.4f (%.2f s wall for %s s), CPU %.4f\n", key.first.c_str(), key.second.c_str(), median(wall),
                wall_s[key], number(o.duration_s).c_str(), median(cpu));
  }
  if (o.ceras.size() > 1) {
    std::printf("the second program against the first (median wall s, median CPU s: second / first):\n");
    for (const auto& key : order) {
      const std::pair<std::string, std::string> other{key.first + kOther, key.second};
      if (!per_sim_s.contains(other)) continue;
      std::printf("  %-14s %-10s wall %.2f s / %.2f s = %.2f, CPU %.2f s / %.2f s = %.2f\n", key.first.c_str(),
                  key.second.c_str(), wall_s[other], wall_s[key], per_sim_s[other] / per_sim_s[key],
                  cpu_per_sim_s[other] * o.duration_s, cpu_per_sim_s[key] * o.duration_s,
                  cpu_per_sim_s[other] / cpu_per_sim_s[key]);
    }
  }
  const auto ratios = [&](const char* what, auto& table) {
    for (const std::string& model : o.models) {
      if (!table.contains({"100", model})) continue;
      for (const char* large : {"1600", "1600 speckled"}) {
        if (!table.contains({large, model})) continue;
        std::printf("%s %s/100 (%s): %.2f\n", what, large, model.c_str(), table[{large, model}] / table[{"100", model}]);
      }
    }
  };
  ratios("scale ratio", per_sim_s);
  ratios("CPU scale ratio", cpu_per_sim_s);

  // issue 16's targets, for the default duration of 300 s
  std::printf("targets (medians; %s s simulated):\n", number(o.duration_s).c_str());
  const auto target = [](const std::string& what, double figure, double limit, const char* unit) {
    std::printf("  %-58s %8.2f %s (target <= %g): %s\n", what.c_str(), figure, unit, limit, figure <= limit ? "met" : "NOT met");
  };
  for (const std::string& model : o.models) {
    for (const char* large : {"1600", "1600 speckled"}) {
      if (per_sim_s.contains({large, model}) && per_sim_s.contains({"100", model})) {
        target(std::string("scale ratio ") + large + "/100 (" + model + ")", per_sim_s[{large, model}] / per_sim_s[{"100", model}],
               1.5, "");
      }
    }
  }
  for (const std::string& model : o.models) {
    if (wall_s.contains({"1600 speckled", model})) target("episode, 1600 m2 speckled (" + model + ")", wall_s[{"1600 speckled", model}], 15, "s wall");
  }
  for (const std::string& model : o.models) {
    if (wall_s.contains({"office", model})) target("default office episode without video (" + model + ")", wall_s[{"office", model}], 4, "s wall");
  }
  if (wall_s.contains({kVideo.label, kVideoModel})) target("default episode with video", wall_s[{kVideo.label, kVideoModel}], 120, "s wall");
  for (const char* label : {"1600", "1600 speckled"}) {
    for (const std::string& model : o.models) {
      if (!results.contains({label, model})) continue;
      long rss = 0;
      for (const Episode& e : results[{label, model}]) rss = std::max(rss, e.max_rss_kb);
      target(std::string("peak RSS of the ") + label + " m2 episode (" + model + ")", rss / 1024.0, 300, "MB");
    }
  }
  std::error_code ignored;
  std::filesystem::remove_all(work, ignored);
  return 0;
}

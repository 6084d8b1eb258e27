// episode_bench [runs] [duration_s]: (runs 0: only the per-frame cost) the default scenario (office, curiosity, lockstep), cut to
// duration_s of simulated time (default 60), run `runs` times (default 3) without and with its
// default video (640x480, 30 frames per simulated second), alternating so that the machine's
// load falls on both alike. Prints each run's wall seconds, the medians, their ratio and the
// speed against real time (target: with video, simulated time >= wall time).
//
// Then the video's cost per frame: the episode's frames (qpos and sonar cones, 30 per simulated
// second, captured during one more episode without video) replayed into a render::Recorder with
// the episode's options; the recorder's stage medians (render, read-back, overlays, encode).
// The replay has no map inset or text (the runner's overlay needs its agent), so the overlay
// figure is a lower bound.
//
// episode_bench --workers 1,2 [runs] [duration_s]: instead, the default scenario without video
// with each of those CRANIUM worker counts in turn, `runs` times (default 5); each run's wall
// seconds, the medians, and whether the traces are the same for every count.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <span>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

#include "experiments/episode.hpp"
#include "experiments/scenario.hpp"
#include "render/recorder.hpp"
#include "robots/simulation.hpp"
#include "robots/world.hpp"

namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : (v[n / 2 - 1] + v[n / 2]) / 2.0;
}

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

struct Run {
  double wall_s = 0.0;
  experiments::EpisodeResult result;
};

Run run(const experiments::Scenario& scenario, const std::filesystem::path& out,
        std::function<void(robots::PhysicsLoop&)> before_run = {}) {
  const auto start = std::chrono::steady_clock::now();
  Run r;
  r.result = experiments::run_episode(scenario, {.out_dir = out, .before_run = std::move(before_run)});
  r.wall_s = seconds_since(start);
  return r;
}

render::FrameState frame_of(const robots::Simulation& sim, double sonar_max_range) {
  render::FrameState f;
  f.sim_time = static_cast<double>(sim.time_ms()) / 1000.0;
  f.qpos.assign(sim.data()->qpos, sim.data()->qpos + sim.model()->nq);
  // no cones before the first scan
  const auto cones = sim.sonar_scan().time_ms >= 0 ? sim.sonar_cones() : std::span<const robots::SonarCone>();
  for (std::size_t i = 0; i < cones.size(); ++i) {
    render::SonarCone cone;
    cone.origin = {cones[i].origin[0], cones[i].origin[1], cones[i].origin[2]};
    cone.direction = {cones[i].direction[0], cones[i].direction[1], cones[i].direction[2]};
    cone.half_angle = cones[i].half_angle;
    if (i < sim.sonar_scan().range_m.size()) cone.range = sim.sonar_scan().range_m[i];
    cone.max_range = sonar_max_range;
    f.sonars.push_back(cone);
  }
  f.bumpers_pressed = sim.bumper_pressed();
  return f;
}

std::string read_file(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// The default episode without video with each worker count in turn, `runs` times.
int compare_workers(const std::vector<int>& workers, int runs, const std::string& duration) {
  const std::filesystem::path out = std::filesystem::temp_directory_path() / ("episode_bench_" + std::to_string(getpid()));
  experiments::Scenario scenario = experiments::load_scenario(experiments::default_scenario_path());
  experiments::set_parameter(scenario, "run.duration_s", duration, "episode_bench");
  experiments::set_parameter(scenario, "video.enabled", "false", "episode_bench");
  std::printf("episode_bench: %s, model %s, %s, %.0f s simulated, no video, CRANIUM workers", scenario.world_file.filename().c_str(),
              scenario.model.c_str(), experiments::to_string(scenario.mode), scenario.duration_s);
  for (const int w : workers) std::printf(" %d", w);
  std::printf(" in turn, %d runs each\n", runs);
  std::vector<std::vector<double>> wall(workers.size());
  std::string first_trace;
  bool same_traces = true;
  for (int i = 0; i < runs; ++i) {
    std::printf("  run %d:", i + 1);
    for (std::size_t w = 0; w < workers.size(); ++w) {
      experiments::Scenario s = scenario;
      experiments::set_parameter(s, "cranium.workers", std::to_string(workers[w]), "episode_bench");
      const std::filesystem::path dir = out / ("w" + std::to_string(workers[w]) + "_" + std::to_string(i));
      const Run r = run(s, dir);
      wall[w].push_back(r.wall_s);
      std::printf("  %d workers %6.2f s (%s)", workers[w], r.wall_s, r.result.metrics.status.c_str());
      // the trace as written (zstd frames, deterministic) and its index; a missing file
      // (empty) is not a match
      const std::string trace = read_file(dir / "trace.jsonl.zst") + read_file(dir / "trace.index.json");
      if (i == 0 && w == 0) first_trace = trace;
      else same_traces = same_traces && trace == first_trace;
      same_traces = same_traces && !trace.empty();
      std::filesystem::remove_all(dir);
    }
    std::printf("\n");
    std::fflush(stdout);
  }
  std::printf("median wall s:");
  for (std::size_t w = 0; w < workers.size(); ++w) std::printf("  %d workers %.2f", workers[w], median(wall[w]));
  std::printf("\ntrace.jsonl.zst and trace.index.json the same for every worker count and run: %s\n", same_traces ? "yes" : "NO");
  std::error_code ignored;
  std::filesystem::remove_all(out, ignored);
  return same_traces ? 0 : 1;
}

}  // namespace

int bench_main(int argc, char** argv);

int main(int argc, char** argv) {
  try {
    return bench_main(argc, argv);
  } catch (const experiments::ScenarioError& e) {
    std::fprintf(stderr, "%s\n", e.what());  // a bad duration: one line, exit 2
    return 2;
  }
}

int bench_main(int argc, char** argv) {
  if (argc > 1 && std::string(argv[1]) == "--workers") {
    std::vector<int> workers;
    if (argc > 2) {
      std::string list = argv[2];
      for (std::size_t at = 0; at <= list.size();) {
        const std::size_t comma = std::min(list.find(',', at), list.size());
        const int w = std::atoi(list.substr(at, comma - at).c_str());
        if (w < 1 || w > 64) {
          workers.clear();
          break;
        }
        workers.push_back(w);
        at = comma + 1;
      }
    }
    const int runs = argc > 3 ? std::atoi(argv[3]) : 5;
    if (workers.empty() || runs < 1) {
      std::fprintf(stderr, "usage: episode_bench --workers N[,N...] (each 1 to 64) [runs >= 1] [duration_s]\n");
      return 2;
    }
    return compare_workers(workers, runs, argc > 4 ? argv[4] : "300");
  }
  const int runs = argc > 1 ? std::atoi(argv[1]) : 3;
  const std::string duration = argc > 2 ? argv[2] : "60";
  if (runs < 0) {  // 0: only the per-frame cost
    std::fprintf(stderr, "usage: episode_bench [runs >= 0] [duration_s]\n");
    return 2;
  }
  const std::filesystem::path out = std::filesystem::temp_directory_path() / ("episode_bench_" + std::to_string(getpid()));

  experiments::Scenario with_video = experiments::load_scenario(experiments::default_scenario_path());
  experiments::set_parameter(with_video, "run.duration_s", duration, "episode_bench");
  experiments::set_parameter(with_video, "video.enabled", "true", "episode_bench");
  experiments::Scenario without_video = with_video;
  experiments::set_parameter(without_video, "video.enabled", "false", "episode_bench");
  const double sim_s = with_video.duration_s;
  std::printf("episode_bench: %s, model %s, %s, %.0f s simulated, video %dx%d at %.0f fps, %d runs each\n",
              with_video.world_file.filename().c_str(), with_video.model.c_str(), experiments::to_string(with_video.mode),
              sim_s, with_video.video.width, with_video.video.height, with_video.video.fps, runs);

  std::vector<double> plain_s, video_s;
  for (int i = 0; i < runs; ++i) {
    const Run a = run(without_video, out / ("plain" + std::to_string(i)));
    const Run b = run(with_video, out / ("video" + std::to_string(i)));
    plain_s.push_back(a.wall_s);
    video_s.push_back(b.wall_s);
    std::printf("  run %d: without video %6.2f s (%s), with video %6.2f s (%s, %lld frames, %lld dropped%s)\n", i + 1,
                a.wall_s, a.result.metrics.status.c_str(), b.wall_s, b.result.metrics.status.c_str(),
                static_cast<long long>(b.result.metrics.video.frames), static_cast<long long>(b.result.metrics.video.dropped),
                b.result.metrics.video.error ? (", error: " + *b.result.metrics.video.error).c_str() : "");
    std::fflush(stdout);
  }
  if (runs > 0) {
    const double plain = median(plain_s), video = median(video_s);
    std::printf("median wall s: without video %.2f, with video %.2f; ratio %.2f\n", plain, video, video / plain);
  std::printf("simulated s per wall s: without video %.2f, with video %.2f (target with video >= 1: %s)\n",
                sim_s / plain, sim_s / video, sim_s / video >= 1.0 ? "met" : "NOT met");
  }

  // the per-frame cost, on this episode's own trajectory
  std::vector<render::FrameState> frames;
  const double sonar_max_range = with_video.robot.sonar.max_range;
  const auto period_ms = static_cast<cranium::TimeMs>(1000.0 / with_video.video.fps);
  const Run capture = run(without_video, out / "capture", [&](robots::PhysicsLoop& loop) {
    for (cranium::TimeMs t = 0; t < static_cast<cranium::TimeMs>(sim_s * 1000); t += period_ms) {
      loop.schedule(t, [&frames, sonar_max_range](robots::Simulation& sim) { frames.push_back(frame_of(sim, sonar_max_range)); });
    }
  });
  const robots::World world = robots::World::from_mjcf(with_video.world_file);
  render::RecorderOptions options;
  options.video_path = out / "replay.mp4";
  options.width = with_video.video.width;
  options.height = with_video.video.height;
  options.fps = with_video.video.fps;
  const auto start = std::chrono::steady_clock::now();
  render::Recorder recorder(*world.model(), options);
  for (render::FrameState& f : frames) recorder.submit(std::move(f));
  const render::RecorderStats stats = recorder.close();
  const double replay_s = seconds_since(start);
  std::printf("per frame (median of %lld frames replayed from the episode, %s): render %.2f ms, read-back %.2f ms, "
              "overlays %.2f ms (no map inset), encode %.2f ms, total %.2f ms; replay wall %.2f s = %.2f ms a frame\n",
              static_cast<long long>(stats.rendered), capture.result.metrics.status.c_str(), stats.median.render_ms,
              stats.median.readback_ms, stats.median.overlay_ms, stats.median.encode_ms, stats.median.total_ms, replay_s,
              1000.0 * replay_s / std::max<std::int64_t>(1, stats.rendered));
  std::error_code ignored;
  std::filesystem::remove_all(out, ignored);
  return 0;
}

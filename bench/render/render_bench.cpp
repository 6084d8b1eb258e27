// render_bench [frames] [runs] [only]: the cost of a video frame in the office world at 640x480;
// `only` keeps the configurations whose name contains it (e.g. "default").
//
// A scripted drive through the office (corridor, two rooms) is turned into FrameStates up front,
// as the episode runner would hand them over: qpos, the eight sonar cones with ranges from
// mj_ray, a growing occupancy map with path, attention arrow, novelty marks and target, and the
// text overlay. Each configuration renders and encodes them to an H.264 MP4 `runs` times.
// Reported per configuration, as the median over runs of each run's median: the render thread's
// stages (render, read-back, overlays, encode); wall time per frame for the whole recording
// (submit to close); and process CPU time per frame (every thread: the render thread, llvmpipe's
// workers, x264's threads), which is what must fit on one core next to physics and CERA.
// Set LP_NUM_THREADS=1 to keep llvmpipe to one thread.
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

#include <mujoco/mujoco.h>

#include "render/recorder.hpp"

namespace {

using render::FrameState;
using render::RecorderOptions;

constexpr double kPi = std::numbers::pi;
constexpr double kFps = 30.0;

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};

struct Pose {
  double x, y, heading;
};

// Through the office at 0.5 m/s, turning in place at 1.5 rad/s at each waypoint.
std::vector<Pose> drive(int frames) {
  const std::vector<std::pair<double, double>> waypoints = {
      {0.0, 0.0}, {3.0, 0.0}, {3.0, -2.5}, {3.0, 0.0}, {-0.0, 0.0}, {0.0, 2.5}, {0.0, 0.0}, {-3.0, 0.0}};
  std::vector<Pose> poses;
  double x = 0.0, y = 0.0, heading = 0.0;
  std::size_t next = 1;
  const double step = 0.5 / kFps, turn = 1.5 / kFps;
  while (static_cast<int>(poses.size()) < frames) {
    poses.push_back({x, y, heading});
    const auto [tx, ty] = waypoints[next];
    const double dx = tx - x, dy = ty - y, distance = std::hypot(dx, dy);
    if (distance < 1e-9) {
      next = (next + 1) % waypoints.size();
      continue;
    }
    const double error = std::remainder(std::atan2(dy, dx) - heading, 2 * kPi);
    if (std::abs(error) > 1e-3) {
      heading += std::clamp(error, -turn, turn);
    } else {
      const double advance = std::min(step, distance);
      x += advance * dx / distance;
      y += advance * dy / distance;
    }
  }
  return poses;
}

bool inside_geom(const mjModel& m, const mjData& d, int g, double x, double y) {
  const mjtNum* pos = d.geom_xpos + 3 * g;
  const mjtNum* mat = d.geom_xmat + 9 * g;
  const double rx = x - pos[0], ry = y - pos[1];
  const double lx = mat[0] * rx + mat[3] * ry, ly = mat[1] * rx + mat[4] * ry;  // into the geom frame
  const mjtNum* size = m.geom_size + 3 * g;
  if (m.geom_type[g] == mjGEOM_BOX) return std::abs(lx) <= size[0] && std::abs(ly) <= size[1];
  if (m.geom_type[g] == mjGEOM_CYLINDER) return std::hypot(lx, ly) <= size[0];
  return false;
}

// The frames an episode would hand over, built from the office model.
std::vector<FrameState> episode_frames(const mjModel& m, int count) {
  std::unique_ptr<mjData, DataDeleter> d(mj_makeData(&m));
  const int joint = mj_name2id(&m, mjOBJ_JOINT, "pioneer_root");
  const int robot = mj_name2id(&m, mjOBJ_BODY, "pioneer");
  const int qadr = m.jnt_qposadr[joint];
  std::vector<int> sonars;
  for (int i = 0; i < 8; ++i) sonars.push_back(mj_name2id(&m, mjOBJ_SITE, ("sonar" + std::to_string(i)).c_str()));
  const mjtByte walls[mjNGROUP] = {0, 1, 0, 0, 0, 0};

  render::MapGrid grid;
  grid.width = 130;
  grid.height = 100;
  grid.resolution = 0.1;
  grid.origin = {-6.5, -5.0};
  grid.cells.assign(static_cast<std::size_t>(grid.width) * grid.height, -1);
  std::size_t known = 0;

  std::vector<FrameState> frames;
  std::vector<render::Vec2> path;
  const std::vector<Pose> poses = drive(count);
  for (int i = 0; i < count; ++i) {
    const Pose& p = poses[i];
    FrameState f;
    f.sim_time = i / kFps;
    f.qpos.assign(m.qpos0, m.qpos0 + m.nq);
    f.qpos[qadr + 0] = p.x;
    f.qpos[qadr + 1] = p.y;
    f.qpos[qadr + 3] = std::cos(p.heading / 2);
    f.qpos[qadr + 6] = std::sin(p.heading / 2);
    std::copy(f.qpos.begin(), f.qpos.end(), d->qpos);
    mj_kinematics(&m, d.get());

    for (int site : sonars) {
      render::SonarCone cone;
      const mjtNum* o = d->site_xpos + 3 * site;
      const mjtNum axis[3] = {d->site_xmat[9 * site + 2], d->site_xmat[9 * site + 5], d->site_xmat[9 * site + 8]};
      cone.origin = {o[0], o[1], o[2]};
      cone.direction = {axis[0], axis[1], axis[2]};
      int hit_geom = -1;
      const mjtNum hit = mj_ray(&m, d.get(), o, axis, walls, 1, robot, &hit_geom);
      cone.range = (hit >= 0 && hit <= cone.max_range) ? hit : INFINITY;
      f.sonars.push_back(cone);
    }
    f.bumpers_pressed.assign(10, false);

    // the map fills in around the robot
    for (int row = 0; row < grid.height; ++row) {
      for (int col = 0; col < grid.width; ++col) {
        std::int8_t& cell = grid.cells[static_cast<std::size_t>(row) * grid.width + col];
        const double cx = grid.origin.x + (col + 0.5) * grid.resolution;
        const double cy = grid.origin.y + (row + 0.5) * grid.resolution;
        if (cell >= 0 || std::hypot(cx - p.x, cy - p.y) > 2.5) continue;
        cell = 0;
        for (int g = 0; g < m.ngeom; ++g) {
          if (m.geom_group[g] == 1 && inside_geom(m, *d, g, cx, cy)) cell = 100;
        }
        ++known;
      }
    }
    path.push_back({p.x, p.y});
    f.map.grid = grid;
    f.map.path = path;
    f.map.robot = render::Pose2{p.x, p.y, p.heading};
    f.map.attention = render::Vec2{p.x + 1.5 * std::cos(p.heading + 0.4), p.y + 1.5 * std::sin(p.heading + 0.4)};
    f.map.novelty = {{{2.0, 0.5}, 0.3}, {{-1.0, -0.4}, std::nullopt}};
    f.map.behavior_target = render::Vec2{3.0, -2.5};
    f.text.cognitive_model = "curiosity";
    f.text.behavior = "explore_towards(3.0, -2.5)";
    f.text.winning_percepts = {"nearest_obstacle", "novelty", "corridor"};
    f.text.emotion = "curious";
    f.coverage = static_cast<double>(known) / grid.cells.size();
    frames.push_back(std::move(f));
  }
  return frames;
}

double cpu_seconds() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  const auto seconds = [](const timeval& t) { return t.tv_sec + t.tv_usec * 1e-6; };
  return seconds(usage.ru_utime) + seconds(usage.ru_stime);
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

struct Figures {
  double startup_ms, render_ms, readback_ms, overlay_ms, encode_ms, total_ms, wall_ms, cpu_ms;
};

Figures measure(const mjModel& model, RecorderOptions options, const std::vector<FrameState>& frames, int runs) {
  std::vector<double> startup, render, readback, overlay, encode, total, wall, cpu;
  for (int run = 0; run < runs; ++run) {
    const auto t0 = std::chrono::steady_clock::now();
    render::Recorder recorder(model, options);
    const auto t1 = std::chrono::steady_clock::now();
    const double cpu0 = cpu_seconds();
    for (const FrameState& frame : frames) recorder.submit(frame);
    const render::RecorderStats stats = recorder.close();
    const auto t2 = std::chrono::steady_clock::now();
    const double n = static_cast<double>(stats.rendered);
    startup.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
    render.push_back(stats.median.render_ms);
    readback.push_back(stats.median.readback_ms);
    overlay.push_back(stats.median.overlay_ms);
    encode.push_back(stats.median.encode_ms);
    total.push_back(stats.median.total_ms);
    wall.push_back(std::chrono::duration<double, std::milli>(t2 - t1).count() / n);
    cpu.push_back((cpu_seconds() - cpu0) * 1000.0 / n);
  }
  return {median(startup), median(render), median(readback), median(overlay),
          median(encode),  median(total),  median(wall),     median(cpu)};
}

}  // namespace

int main(int argc, char** argv) {
  const int frame_count = argc > 1 ? std::atoi(argv[1]) : 150;
  const int runs = argc > 2 ? std::atoi(argv[2]) : 3;
  const std::string only = argc > 3 ? argv[3] : "";
  if (frame_count < 1 || runs < 1 || argc > 4) {
    std::fprintf(stderr, "usage: render_bench [frames >= 1] [runs >= 1] [configuration name part]\n");
    return 2;
  }
  const char* world = CERA_SOURCE_DIR "/models/mjcf/worlds/office.xml";
  char error[1000] = "";
  std::unique_ptr<mjModel, ModelDeleter> model(mj_loadXML(world, nullptr, error, sizeof error));
  if (!model) {
    std::fprintf(stderr, "render_bench: %s: %s\n", world, error);
    return 1;
  }
  const std::vector<FrameState> frames = episode_frames(*model, frame_count);
  const std::filesystem::path folder = std::filesystem::temp_directory_path() / "cera_render_bench";
  std::filesystem::create_directories(folder);

  const RecorderOptions defaults = [&] {
    RecorderOptions o;
    o.video_path = folder / "video.mp4";
    return o;
  }();
  struct Config {
    const char* name;
    RecorderOptions options;
  };
  std::vector<Config> configs;
  const auto add = [&](const char* name, auto change) {
    RecorderOptions o = defaults;
    change(o);
    configs.push_back({name, o});
  };
  add("default (no shadows, no MSAA, map+text)", [](RecorderOptions&) {});
  add("shadows 512", [](RecorderOptions& o) { o.shadow_size = 512; });
  add("shadows 1024", [](RecorderOptions& o) { o.shadow_size = 1024; });
  add("shadows 2048", [](RecorderOptions& o) { o.shadow_size = 2048; });
  add("MSAA 4", [](RecorderOptions& o) { o.multisamples = 4; });
  add("shadows 1024 + MSAA 4", [](RecorderOptions& o) { o.shadow_size = 1024; o.multisamples = 4; });
  add("+ top-down view", [](RecorderOptions& o) { o.show_topdown = true; });
  add("no map inset, no text", [](RecorderOptions& o) { o.show_map_inset = o.show_text = false; });
  add("no sonar cones", [](RecorderOptions&) {});  // frames without cones, below
  add("no video file (render only)", [](RecorderOptions& o) { o.video_path.clear(); });

  std::vector<FrameState> without_cones = frames;
  for (FrameState& f : without_cones) f.sonars.clear();

  const char* lp = std::getenv("LP_NUM_THREADS");
  std::printf("render_bench: office world, %dx%d, %d frames x %d runs, LP_NUM_THREADS=%s\n", defaults.width,
              defaults.height, frame_count, runs, lp ? lp : "(unset: llvmpipe uses every core)");
  std::printf("medians over runs of per-run medians, ms per frame; cpu = process CPU time per frame\n\n");
  std::printf("%-40s %8s %7s %9s %8s %7s %7s %7s %7s %9s\n", "configuration", "startup", "render", "readback",
              "overlay", "encode", "total", "wall", "cpu", "cpu/dflt");
  double default_cpu = 0.0;
  for (const Config& c : configs) {
    if (std::string(c.name).find(only) == std::string::npos) continue;
    const bool cones = std::string(c.name) != "no sonar cones";
    const Figures f = measure(*model, c.options, cones ? frames : without_cones, runs);
    if (default_cpu == 0.0) default_cpu = f.cpu_ms;
    std::printf("%-40s %8.0f %7.2f %9.2f %8.2f %7.2f %7.2f %7.2f %7.2f %9.2f\n", c.name, f.startup_ms, f.render_ms,
                f.readback_ms, f.overlay_ms, f.encode_ms, f.total_ms, f.wall_ms, f.cpu_ms, f.cpu_ms / default_cpu);
    std::fflush(stdout);
  }
  std::filesystem::remove_all(folder);
  return 0;
}

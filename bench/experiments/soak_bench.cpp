// soak_bench [minutes] [mode] [trace]: the default scenario (office, curiosity) for `minutes` of
// simulated time (default 60) in `mode` (default fast; lockstep also works), without video,
// trace level `trace` (default standard). Resident memory (/proc/self/statm) is sampled on the
// physics thread at every simulated minute; prints the first and last ten minutes' samples, the
// growth between them, and the episode's status, wall time and trace size.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "experiments/episode.hpp"
#include "experiments/scenario.hpp"
#include "robots/simulation.hpp"

namespace {

double resident_mib() {
  std::ifstream statm("/proc/self/statm");
  long size_pages = 0, resident_pages = 0;
  statm >> size_pages >> resident_pages;
  return static_cast<double>(resident_pages) * static_cast<double>(sysconf(_SC_PAGESIZE)) / (1024.0 * 1024.0);
}

struct Sample {
  int minute = 0;
  double wall_s = 0.0;
  double resident_mib = 0.0;
};

}  // namespace

int main(int argc, char** argv) {
  const int minutes = argc > 1 ? std::atoi(argv[1]) : 60;
  const std::string mode = argc > 2 ? argv[2] : "fast";
  const std::string trace = argc > 3 ? argv[3] : "standard";
  if (minutes < 1) {
    std::fprintf(stderr, "usage: soak_bench [minutes >= 1] [lockstep|fast] [none|commands|standard|full]\n");
    return 2;
  }
  experiments::Scenario scenario = experiments::load_scenario(experiments::default_scenario_path());
  experiments::set_parameter(scenario, "run.duration_s", std::to_string(minutes * 60), "soak_bench");
  experiments::set_parameter(scenario, "run.mode", mode, "soak_bench");
  experiments::set_parameter(scenario, "trace.level", trace, "soak_bench");
  experiments::set_parameter(scenario, "video.enabled", "false", "soak_bench");
  const std::filesystem::path out = std::filesystem::temp_directory_path() / ("soak_bench_" + std::to_string(getpid()));
  std::printf("soak_bench: %s, model %s, %s, %d simulated minutes, trace %s, no video\n",
              scenario.world_file.filename().c_str(), scenario.model.c_str(), mode.c_str(), minutes, trace.c_str());
  std::fflush(stdout);

  std::vector<Sample> samples;
  samples.reserve(static_cast<std::size_t>(minutes) + 1);  // no allocation on the physics thread
  const auto start = std::chrono::steady_clock::now();
  const auto wall = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  const double before_mib = resident_mib();
  const experiments::EpisodeResult result = experiments::run_episode(
      scenario, {.out_dir = out, .before_run = [&](robots::PhysicsLoop& loop) {
                   for (int m = 0; m <= minutes; ++m) {
                     loop.schedule(cranium::TimeMs{m} * 60000, [&samples, &wall, m](robots::Simulation&) {
                       samples.push_back({m, wall(), resident_mib()});
                     });
                   }
                 }});
  const double wall_s = wall();

  std::error_code size_error;
  const auto trace_bytes = std::filesystem::file_size(out / "trace.jsonl.zst", size_error);
  std::printf("status %s, %.1f simulated s in %.1f wall s (%.1fx real time), %llu cycles, trace %.1f MiB\n",
              result.metrics.status.c_str(), result.metrics.sim_time_s, wall_s, result.metrics.sim_time_s / wall_s,
              static_cast<unsigned long long>(result.metrics.cycles),
              size_error ? 0.0 : static_cast<double>(trace_bytes) / (1024.0 * 1024.0));
  std::printf("resident before the episode: %.1f MiB\n", before_mib);
  std::printf("minute  wall_s  resident_MiB\n");
  for (std::size_t i = 0; i < samples.size(); ++i) {
    if (i <= 10 || i + 11 > samples.size()) {
      std::printf("%6d %7.1f %13.1f\n", samples[i].minute, samples[i].wall_s, samples[i].resident_mib);
    } else if (i == 11) {
      std::printf("   ...\n");
    }
  }
  if (samples.size() >= 20) {
    auto mean = [&](std::size_t from, std::size_t to) {
      double sum = 0.0;
      for (std::size_t i = from; i < to; ++i) sum += samples[i].resident_mib;
      return sum / static_cast<double>(to - from);
    };
    const double first = mean(1, 11), last = mean(samples.size() - 10, samples.size());
    std::printf("mean resident, minutes 1-10: %.1f MiB; last ten samples: %.1f MiB; growth %.1f MiB (%.1f%%)\n", first,
                last, last - first, 100.0 * (last - first) / first);
  }
  std::error_code ignored;
  std::filesystem::remove_all(out, ignored);
  return 0;
}

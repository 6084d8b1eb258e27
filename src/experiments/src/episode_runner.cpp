// One episode, start to finish (episode.hpp). The physics thread runs observe_step(), the
// caller's thread runs cera_cycle() (in lockstep the two are one thread, taking turns); they
// share nothing but what PhysicsLoop exchanges and the video's overlay slot (guarded in
// EpisodeVideo).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <system_error>

#include "agent_views.hpp"
#include "cera/agent.hpp"
#include "episode_events.hpp"
#include "episode_expectations.hpp"
#include "episode_folder.hpp"
#include "episode_report.hpp"
#include "episode_setup.hpp"
#include "episode_trace.hpp"
#include "episode_video.hpp"
#include "episode_watchdog.hpp"
#include "experiments/episode.hpp"
#include "experiments/output_files.hpp"
#include "render/coverage_png.hpp"
#include "render/map_png.hpp"
#include "robots/simulation.hpp"
#include "scenario_values.hpp"

namespace experiments {

namespace {

using Clock = std::chrono::steady_clock;

constexpr TimeMs kCoveragePeriodMs = 1000;  // coverage.csv: one row per simulated second
constexpr TimeMs kPathPeriodMs = 100;       // the robot's believed path, for map.png and the video

// Clears what an earlier episode left in the folder, metrics.json first, so that no reader
// takes the old files for this episode's.
void prepare_folder(const std::filesystem::path& dir) {
  for (const std::string& name : detail::episode_outputs()) {
    std::filesystem::remove(dir / name);
    std::filesystem::remove(temporary_path(dir / name));
  }
  std::filesystem::remove(render::partial_video_path(dir / "video.mp4"));
}

cera::CeraConfig agent_config(const Scenario& s) {
  cera::CeraConfig c;
  c.core.period_ms = s.model_period_ms;
  c.scheduling = s.mode == robots::LoopMode::lockstep ? cranium::Scheduling::rounds : cranium::Scheduling::free_running;
  c.workers = s.workers;
  c.trace_events = detail::trace_events(s.trace);
  return c;
}

robots::LoopConfig loop_config(const Scenario& s, int steps_per_cycle) {
  return robots::LoopConfig{s.mode, steps_per_cycle, s.duration_s, s.realtime_factor};
}

// map_error.png's banner: accuracy and the two kinds of error, in words.
std::string map_error_banner(const MapQuality& q) {
  char text[160];
  std::snprintf(text, sizeof text, "right (green)  false free (red) %.2f m2  false occupied (blue) %.2f m2  accuracy %s",
                q.false_free_m2, q.false_occupied_m2,
                q.accuracy ? (detail::format_number(std::round(*q.accuracy * 1000.0) / 10.0) + " %").c_str() : "n/a");
  return text;
}

// A map of unknown cells for map.png when the robot never published one.
render::MapGrid unknown_map() {
  render::MapGrid g;
  g.width = g.height = 40;
  g.resolution = 0.1;
  g.origin = {-2.0, -2.0};
  g.cells.assign(40 * 40, -1);
  return g;
}

class Episode {
 public:
  Episode(detail::EpisodeSetup& setup, const EpisodeOptions& options, Clock::time_point started)
      : setup_(setup),
        s_(setup.scenario),
        options_(options),
        dir_(options.out_dir),
        started_(started),
        steps_per_cycle_(static_cast<std::uint64_t>(setup.steps_per_cycle)),
        sim_(setup.world, *s_.start, s_.robot, s_.noise, s_.seed),
        loop_(sim_, loop_config(s_, setup.steps_per_cycle)),
        trace_(dir_, s_.trace, s_.trace_format, s_.expectations, options.write_report),
        coverage_(setup.ground_truth, *s_.start),
        map_quality_(std::move(setup.fine_ground_truth), *s_.start),
        video_(setup.world, s_, dir_ / "video.mp4"),
        last_pose_(*s_.start),
        odometry_error_(*s_.start),
        watchdog_(std::chrono::milliseconds(s_.watchdog_ms), [this](TimeMs at) { on_hang(at); }) {}

  EpisodeResult run() {
    robots::LoopResult result;
    try {
      agent_ = std::make_unique<cera::CeraAgent>(loop_.services(), agent_config(s_), std::move(setup_.model), &trace_);
    } catch (const std::exception& e) {
      model_error_ = std::string("the agent could not be built: ") + e.what();
    }
    if (agent_) {
      loop_.set_step_observer([this](const robots::StepView& v) { observe_step(v); });
      if (setup_.scripted_model) setup_.scripted_model->set_trace(&trace_);
      detail::schedule_events(s_.events, loop_, trace_);
      if (options_.before_run) options_.before_run(loop_);
      if (options_.coverage_probe) {
        options_.coverage_probe([this](const cera::OccupancyGrid& map) { return coverage_.measure(map); });
      }
      result = loop_.run([this](TimeMs now) { cera_cycle(now); });
      try {
        look_at_agent(result.end_ms, true);
      } catch (const std::exception& e) {  // an agent that failed may not show itself any more
        if (!model_error_) model_error_ = std::string("the agent's final snapshot failed: ") + e.what();
      }
    }
    const std::lock_guard lock(physics_state_);  // the physics thread has ended
    contacts_.finish(result.end_ms);
    return finish(result, true);
  }

 private:
  // --- physics thread ------------------------------------------------------------------
  void observe_step(const robots::StepView& v) {
    const std::lock_guard lock(physics_state_);
    steps_ = v.step;
    if (v.reflex) reflexes_.push_back(*v.reflex);
    contacts_.observe(step_start_ms_, v.bumper_pressed);  // the panels as sensed when the step began
    step_start_ms_ = v.time_ms;
    path_length_m_ += std::hypot(v.pose.x - last_pose_.x, v.pose.y - last_pose_.y);
    // the odometry was read when the step began, where the robot was before it
    if (v.odometry.time_ms >= 0) odometry_error_.observe({v.odometry.x, v.odometry.y, v.odometry.theta}, last_pose_);
    last_pose_ = v.pose;
    trace_.ground_truth(v.time_ms, v.pose);
    video_.on_step(v);
  }

  // --- CERA thread ---------------------------------------------------------------------
  void cera_cycle(TimeMs now) {
    if (ended_) return;
    if (options_.stop && options_.stop->load()) {
      interrupted_at_ms_ = now;
      return end();
    }
    watchdog_.cycle_started(now);
    try {
      agent_->cycle(now);
    } catch (const std::exception& e) {
      model_error_ = e.what();
    } catch (...) {
      model_error_ = "an exception that is not a std::exception";
    }
    watchdog_.cycle_ended();  // does not return if the watchdog has fired on this cycle meanwhile
    const std::lock_guard lock(cera_state_);
    if (!model_error_) model_error_ = trace_.first_processor_error();
    if (model_error_) return end();
    if (trace_.failed()) {  // the disk is full: the rest could not be kept either
      io_stopped_at_ms_ = now;
      return end();
    }
    ++cycles_done_;
    last_cycle_ms_ = now;
    look_at_agent(now, false);
  }

  void end() {
    ended_ = true;
    loop_.request_stop();
  }

  // Coverage samples, the believed path and the video's overlay, from one snapshot.
  void look_at_agent(TimeMs now, bool last) {
    const bool coverage_due = now >= next_coverage_ms_ || last;
    const bool path_due = now >= next_path_ms_ || last;
    const bool overlay_due = video_.overlay_due(now);
    if (!coverage_due && !path_due && !overlay_due) return;
    const cera::AgentSnapshot snapshot = agent_->snapshot();
    if (path_due) {
      path_.push_back({snapshot.pose.x, snapshot.pose.y});
      next_path_ms_ = (now / kPathPeriodMs + 1) * kPathPeriodMs;
    }
    if (coverage_due) {
      latest_coverage_ = snapshot.map ? coverage_.measure(*snapshot.map) : 0.0;
      const double t = static_cast<double>(now) / 1000.0;
      if (samples_.empty() || samples_.back().time_s < t) samples_.push_back({t, latest_coverage_});
      next_coverage_ms_ = (now / kCoveragePeriodMs + 1) * kCoveragePeriodMs;
      trace_.map(now, snapshot.map);
    }
    if (overlay_due) {
      video_.set_overlay(detail::map_overlay(snapshot, view_grid(snapshot), path_),
                         detail::overlay_text(snapshot, s_.model), latest_coverage_);
    }
    if (coverage_due) latest_counts_ = agent_->counts();  // for a hung episode's metrics
    latest_snapshot_ = snapshot;
  }

  // The video's map, converted again only when the agent publishes a new one.
  render::MapGrid view_grid(const cera::AgentSnapshot& snapshot) {
    if (!snapshot.map) return {};
    if (snapshot.map != grid_source_) {
      const render::Vec2 robot{snapshot.pose.x, snapshot.pose.y};
      grid_ = detail::map_grid(*snapshot.map, std::span(&robot, 1));
      grid_source_ = snapshot.map;
    }
    return grid_;
  }

  // --- after the loop ------------------------------------------------------------------
  // --- the watchdog's thread --------------------------------------------------------------
  // A cycle hung: save the episode as it was at the last finished cycle and end the process
  // (the hung thread holds the agent; nothing can take it back). The physics and the CERA
  // thread stay locked out meanwhile.
  void on_hang(TimeMs at) {
    loop_.request_stop();
    const std::lock_guard cera(cera_state_);
    const std::lock_guard physics(physics_state_);
    hung_ = "a CERA cycle at t = " + detail::format_number(static_cast<double>(at) / 1000.0) +
            " s ran for more than " + std::to_string(s_.watchdog_ms) + " ms (the watchdog's run.watchdog_ms)";
    robots::LoopResult r;
    r.status = robots::LoopStatus::stopped;
    r.end_ms = last_cycle_ms_;
    r.steps = steps_;
    r.cycles = cycles_done_;
    contacts_.finish(std::max(last_cycle_ms_, step_start_ms_));
    try {
      const EpisodeResult result = finish(r, false);
      if (options_.on_hang) options_.on_hang(result);
      std::_Exit(exit_code(result.status));
    } catch (const std::exception& e) {  // metrics.json could not be written: stderr is all there is
      std::fprintf(stderr, "cera: io_error: %s (the episode had ended as model_hung: %s)\n", e.what(), hung_->c_str());
      std::_Exit(exit_code(EpisodeStatus::io_error));
    }
  }

  EpisodeStatus status_of(const robots::LoopResult& r) const {
    if (io_stopped_at_ms_ && !hung_ && !model_error_) return EpisodeStatus::io_error;
    if (hung_) return EpisodeStatus::model_hung;
    if (model_error_) return EpisodeStatus::model_error;
    if (interrupted_at_ms_) return EpisodeStatus::interrupted;
    switch (r.status) {
      case robots::LoopStatus::completed: return EpisodeStatus::completed;
      case robots::LoopStatus::diverged: return EpisodeStatus::diverged;
      case robots::LoopStatus::error: return EpisodeStatus::physics_error;
      case robots::LoopStatus::stopped: return EpisodeStatus::interrupted;
    }
    return EpisodeStatus::physics_error;
  }

  std::string message_of(const robots::LoopResult& r) const {
    if (hung_) return *hung_;
    if (model_error_) return *model_error_;
    if (interrupted_at_ms_) return "stop requested at t = " + detail::format_number(*interrupted_at_ms_ / 1000.0) + " s";
    return r.message;
  }

  // An output that could not be written is given up (no file at its final name, no temporary
  // file); the first such failure is the episode's io_error.
  template <class Write>
  void write_output(const std::filesystem::path& file, Write&& write) {
    try {
      write();
    } catch (const std::exception& e) {
      discard_file(file);
      if (!io_error_) io_error_ = e.what();
    }
  }

  // `agent_alive`: the agent can still be asked for its counts and destroyed (not so when a
  // cycle hung inside it). Throws OutputError when metrics.json cannot be written.
  EpisodeResult finish(const robots::LoopResult& r, bool agent_alive) {
    EpisodeResult out;
    out.out_dir = dir_;
    EpisodeMetrics& m = out.metrics;
    m.scenario = s_.name;
    m.seed = s_.seed;
    m.model = s_.model;
    m.world = s_.world_format == WorldFormat::generated ? "building" : s_.world_file.stem().string();
    m.mode = to_string(s_.mode);
    m.workers = s_.workers;
    m.sim_time_s = static_cast<double>(r.end_ms) / 1000.0;
    m.steps = r.steps;
    m.cycles = r.cycles;
    m.cycles_due = (r.steps + steps_per_cycle_ - 1) / steps_per_cycle_;  // a frame every steps_per_cycle steps from t = 0
    m.reachable_area_m2 = coverage_.reachable_area_m2();
    // before the first cycle ended nothing was mapped: a cycle that hung (or failed) then leaves none
    if (samples_.empty()) samples_.push_back({0.0, 0.0});
    m.coverage_final = samples_.back().coverage;
    std::vector<MapCellVerdict> verdicts;
    if (latest_snapshot_ && latest_snapshot_->map) m.map = map_quality_.measure(*latest_snapshot_->map, &verdicts);
    m.odometry_error_final_m = odometry_error_.final_m();
    m.odometry_error_max_m = odometry_error_.max_m();
    for (double fraction : kCoverageMilestones) m.time_to_coverage_s.emplace_back(fraction, time_to_coverage(samples_, fraction));
    m.path_length_m = path_length_m_;
    m.bumper_events = contacts_.count();
    m.bump_max_duration_s = static_cast<double>(contacts_.max_duration_ms()) / 1000.0;
    const ReflexLatencies latencies = reflex_latencies(reflexes_, contacts_.press_times());
    m.reflex_latency = summarize_latencies(latencies.bump_ms);
    m.avoidance_latency = summarize_latencies(latencies.avoidance_ms);
    m.warnings = setup_.world.load_warnings();
    m.warnings.insert(m.warnings.end(), r.warnings.begin(), r.warnings.end());

    if (agent_ && agent_alive) {
      if (s_.mode != robots::LoopMode::lockstep) {  // let in-flight processors finish first
        agent_->physical_workspace().wait_idle();
        agent_->mission_workspace().wait_idle();
      }
      m.counts = agent_->counts();
      agent_.reset();
    } else if (agent_) {
      m.counts = latest_counts_;
    }
    trace_.commit(agent_alive);  // else the hung thread may still write: the file stays open
    if (options_.write_report) {  // the report's trace summary on another core while the images are written
      if (detail::EpisodeSummary* summary = trace_.report_summary()) summary->finish_in_background();
    }
    if (const std::optional<std::string> trace_error = trace_.io_error()) {
      io_error_ = *trace_error + (io_stopped_at_ms_ ? " (the episode stopped at t = " +
                                                          detail::format_number(*io_stopped_at_ms_ / 1000.0) + " s)"
                                                    : "");
    }
    write_output(dir_ / "coverage.csv", [&] { write_coverage_csv(); });
    write_output(dir_ / "map.png", [&] { write_map_png(m.coverage_final); });
    write_output(dir_ / "map_error.png", [&] { write_map_error_png(m, verdicts); });
    write_output(dir_ / "coverage.png", [&] { write_coverage_png(); });
    m.video = video_.finish(options_.hurry && options_.hurry->load());

    out.status = status_of(r);
    m.message = message_of(r);
    if (!hung_ && !model_error_) {
      if (const std::optional<std::string> shortfall = cycle_shortfall(m.cycles, m.cycles_due)) m.warnings.push_back(*shortfall);
    }
    if (io_error_) {  // the data is incomplete, however the episode ended
      const bool other_end = out.status != EpisodeStatus::completed && out.status != EpisodeStatus::io_error;
      m.message = *io_error_ + (other_end ? " (the episode had ended as " + std::string(to_string(out.status)) + ": " +
                                                m.message + ")"
                                          : "");
      out.status = EpisodeStatus::io_error;
    }
    m.status = to_string(out.status);
    m.expectations = detail::check_expectations(
        s_.expectations, {to_json(m), samples_, contacts_.press_times(), &latencies, trace_.first_posts(), r.end_ms});
    if (const std::string failed = detail::failure_summary(m.expectations); !failed.empty()) {
      if (out.status == EpisodeStatus::completed) {
        out.status = EpisodeStatus::failed_expectations;
        m.status = to_string(out.status);
        m.message = failed;
      } else {
        m.message += " (" + failed + ")";
      }
    }
    m.wall_time_s = std::chrono::duration<double>(Clock::now() - started_).count();
    if (options_.write_report) detail::write_report_of_episode(dir_, m, trace_.report_summary());  // shows the wall time so far
    m.wall_time_s = std::chrono::duration<double>(Clock::now() - started_).count();
    try {
      write_file_atomically(dir_ / "metrics.json", to_json(m));  // last: the folder is complete
    } catch (const OutputError& e) {
      throw OutputError(std::string(e.what()) + (io_error_ ? " (after " + *io_error_ + ")" : ""));
    }
    return out;
  }

  void write_coverage_csv() const {
    std::string csv = "time_s,coverage\n";
    for (const CoverageSample& s : samples_) {
      csv += detail::format_number(s.time_s) + "," + detail::format_number(s.coverage) + "\n";
    }
    write_file_atomically(dir_ / "coverage.csv", csv);
  }

  void write_map_png(double coverage_final) const {
    render::MapOverlay map;
    if (latest_snapshot_ && latest_snapshot_->map) {
      map = detail::map_overlay(*latest_snapshot_, detail::map_grid(*latest_snapshot_->map, path_), path_);
    } else {
      map.grid = unknown_map();
      map.path = path_;
    }
    render::write_map_png(temporary_path(dir_ / "map.png"), map, coverage_final);
    commit_file(dir_ / "map.png");
  }

  void write_map_error_png(const EpisodeMetrics& m, const std::vector<MapCellVerdict>& verdicts) const {
    render::MapErrorGrid errors;
    if (latest_snapshot_ && latest_snapshot_->map && !verdicts.empty()) {
      errors = detail::map_error_grid(*latest_snapshot_->map, verdicts, path_);
    } else {  // no map: all unknown, the size map.png gives an unknown map
      const render::MapGrid unknown = unknown_map();
      errors.width = unknown.width;
      errors.height = unknown.height;
      errors.cells.assign(static_cast<std::size_t>(errors.width) * errors.height, render::MapErrorCell::unknown);
    }
    render::write_map_error_png(temporary_path(dir_ / "map_error.png"), errors, map_error_banner(m.map));
    commit_file(dir_ / "map_error.png");
  }

  void write_coverage_png() const {
    std::vector<render::CoverageSample> samples;
    for (const CoverageSample& s : samples_) samples.push_back({s.time_s, s.coverage});
    render::write_coverage_png(temporary_path(dir_ / "coverage.png"), samples);
    commit_file(dir_ / "coverage.png");
  }

  detail::EpisodeSetup& setup_;
  const Scenario& s_;
  const EpisodeOptions& options_;
  std::filesystem::path dir_;
  Clock::time_point started_;
  std::uint64_t steps_per_cycle_;

  robots::Simulation sim_;
  robots::PhysicsLoop loop_;
  detail::EpisodeTrace trace_;          // outlives the agent, which writes to it
  CoverageMeter coverage_;
  MapQualityMeter map_quality_;
  detail::EpisodeVideo video_;
  std::unique_ptr<cera::CeraAgent> agent_;

  // physics thread (and the watchdog's, once it has stopped the physics)
  std::mutex physics_state_;
  ContactEpisodes contacts_;
  TimeMs step_start_ms_ = 0;
  robots::Pose2D last_pose_;
  double path_length_m_ = 0.0;
  OdometryError odometry_error_;
  std::uint64_t steps_ = 0;
  std::vector<robots::ReflexLatency> reflexes_;

  // CERA thread (and the watchdog's, once a cycle hung)
  std::mutex cera_state_;
  bool ended_ = false;
  std::uint64_t cycles_done_ = 0;
  TimeMs last_cycle_ms_ = 0;
  std::optional<std::string> hung_;
  std::optional<cera::AgentCounts> latest_counts_;
  std::optional<TimeMs> interrupted_at_ms_;
  std::optional<std::string> model_error_;
  std::optional<TimeMs> io_stopped_at_ms_;      // a trace line could not be written
  std::optional<std::string> io_error_;         // the first output that could not be written
  TimeMs next_coverage_ms_ = 0;
  TimeMs next_path_ms_ = 0;
  double latest_coverage_ = 0.0;
  std::vector<CoverageSample> samples_;
  std::vector<render::Vec2> path_;
  std::shared_ptr<const cera::OccupancyGrid> grid_source_;
  render::MapGrid grid_;
  std::optional<cera::AgentSnapshot> latest_snapshot_;

  detail::CycleWatchdog watchdog_;      // last: its thread stops before the rest goes
};

}  // namespace

const char* to_string(EpisodeStatus status) {
  switch (status) {
    case EpisodeStatus::completed: return "completed";
    case EpisodeStatus::diverged: return "diverged";
    case EpisodeStatus::physics_error: return "physics_error";
    case EpisodeStatus::model_error: return "model_error";
    case EpisodeStatus::model_hung: return "model_hung";
    case EpisodeStatus::interrupted: return "interrupted";
    case EpisodeStatus::failed_expectations: return "failed_expectations";
    case EpisodeStatus::io_error: return "io_error";
  }
  return "unknown";
}

int exit_code(EpisodeStatus status) {
  switch (status) {
    case EpisodeStatus::completed: return 0;
    case EpisodeStatus::failed_expectations: return 4;
    default: return 3;
  }
}

Scenario resolve_scenario(const Scenario& scenario, const cera::ModelRegistry& models) {
  return detail::prepare_episode(scenario, models).scenario;
}

EpisodeResult run_episode(const Scenario& scenario, const EpisodeOptions& options) {
  const Clock::time_point started = Clock::now();
  detail::EpisodeSetup setup = detail::prepare_episode(scenario, *options.models);  // every check first
  const detail::EpisodeFolder folder = detail::EpisodeFolder::claim(options.out_dir);  // held to the end
  prepare_folder(options.out_dir);
  write_file_atomically(options.out_dir / "scenario.xml", to_xml(setup.scenario));
  if (setup.building) robots::write_building(*setup.building, setup.scenario.building, options.out_dir / "building.yaml");
  Episode episode(setup, options, started);
  return episode.run();
}

std::string model_label(const std::string& model) {
  std::string label = model.substr(model.find_last_of('/') + 1);  // python:/x/wanderlust.py:Wanderlust
  if (const std::size_t py = label.find(".py:"); py != std::string::npos) label.erase(py, 3);
  for (char& c : label) {
    const bool plain = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
    if (!plain) c = '.';
  }
  return label;  // wanderlust.Wanderlust
}

std::filesystem::path default_out_dir(const Scenario& scenario, const std::filesystem::path& base) {
  return base / "results" / (scenario.name + "-" + model_label(scenario.model) + "-seed" + std::to_string(scenario.seed));
}

}  // namespace experiments

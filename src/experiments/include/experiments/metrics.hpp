#pragma once
// Episode metrics, measured against the robots module's ground truth (never shown to the
// agent), and metrics.json.
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "cera/agent.hpp"
#include "cera/occupancy_grid.hpp"
#include "cranium/clock.hpp"
#include "robots/ground_truth.hpp"
#include "robots/physics_loop.hpp"
#include "robots/pose.hpp"

namespace experiments {

using cranium::TimeMs;

// Coverage: the fraction of the free area reachable from the start pose (ground-truth cells)
// that the robot's own map marks known-free. The map is in the odometry frame, anchored at the
// start pose; each ground-truth cell's centre is taken into that frame once, here.
class CoverageMeter {
 public:
  CoverageMeter(const robots::GroundTruthGrid& truth, robots::Pose2D start);
  double measure(const cera::OccupancyGrid& map) const;  // in [0, 1]; 0 when nothing is reachable
  std::size_t reachable_cells() const { return cells_.size(); }
  double reachable_area_m2() const { return area_m2_; }

 private:
  std::vector<cera::Vec2> cells_;  // reachable cells' centres, odometry frame
  double area_m2_ = 0.0;
};

// The coverage fractions whose first time metrics.json gives (time_to_coverage_s).
inline constexpr double kCoverageMilestones[] = {0.5, 0.8};

struct CoverageSample {
  double time_s = 0.0;
  double coverage = 0.0;
};

// The first sample time at which coverage reached `fraction`; nothing if it never did.
std::optional<double> time_to_coverage(std::span<const CoverageSample> samples, double fraction);

// Bumper contact episodes from the physics' panel states, one call per step with the time
// the state was sensed. An episode starts when some panel is pressed and ends when none is;
// a release shorter than `bridge_ms` (contact chatter while pushing a wall) does not end it.
class ContactEpisodes {
 public:
  explicit ContactEpisodes(TimeMs bridge_ms = 100) : bridge_ms_(bridge_ms) {}
  void observe(TimeMs sensed_ms, const std::vector<bool>& pressed);
  void finish(TimeMs end_ms);                 // an episode still open ends here

  int count() const { return count_; }
  TimeMs max_duration_ms() const { return max_duration_ms_; }
  // When any panel went from released to pressed, in time order (the bump reflexes' stimuli).
  const std::vector<TimeMs>& press_times() const { return press_times_; }

 private:
  TimeMs bridge_ms_;
  std::vector<bool> last_;
  std::vector<TimeMs> press_times_;
  int count_ = 0;
  bool in_contact_ = false;
  bool open_ = false;                         // an episode that may still be bridged
  TimeMs start_ms_ = 0;
  TimeMs released_ms_ = 0;
  TimeMs max_duration_ms_ = 0;
};

struct LatencySummary {
  std::size_t count = 0;
  std::optional<double> p50_ms;               // nearest-rank percentiles; nothing without data
  std::optional<double> p99_ms;
  std::optional<double> max_ms;
};

LatencySummary summarize_latencies(std::vector<double> latencies_ms);

// Reflex latency from the physics loop's records. A reflex command names its stimulus
// (MotorCommand::stimulus_ms); the bump reflexes are those whose stimulus is a bumper press.
// For each press answered, the latency is from the press to the first such command applied.
struct ReflexLatencies {
  std::vector<double> bump_ms;                // one per answered press, in press order
  std::vector<TimeMs> answered_press_ms;      // the press each of bump_ms answers
  std::size_t other_stimuli = 0;              // stimuli that were no bumper press (avoidance)
};
ReflexLatencies reflex_latencies(std::span<const robots::ReflexLatency> reflexes,
                                 std::span<const TimeMs> press_times);

struct VideoOutcome {
  bool enabled = false;                       // asked for by the scenario
  bool written = false;                       // video.mp4 exists
  std::int64_t frames = 0;                    // rendered
  std::int64_t dropped = 0;                   // refused by a full queue (realtime)
  std::optional<std::string> error;           // why the video was dropped (render_error)
};

// One expectation of the scenario, checked at the end of the episode.
struct ExpectationOutcome {
  std::string expectation;                    // what was expected, e.g. "bumper_events <= 3"
  std::string origin;                         // "FILE:LINE" of the expectation
  std::optional<double> measured;             // nothing when there was nothing to measure
  double bound = 0.0;
  bool passed = false;
  // How far the measured value is on the right side of the bound (negative: failed by that
  // much), in the measured value's unit; nothing when nothing was measured.
  std::optional<double> margin;
  std::string note;                           // what was measured, in words
};

struct EpisodeMetrics {
  std::string status;                         // see EpisodeStatus
  std::string message;
  std::string scenario;
  std::uint64_t seed = 0;
  std::string model;
  std::string world;
  std::string mode;
  int workers = 0;
  double sim_time_s = 0.0;
  double wall_time_s = 0.0;
  std::uint64_t steps = 0;
  std::uint64_t cycles = 0;
  std::uint64_t cycles_due = 0;               // frames offered to CERA: one per cycle period
  double reachable_area_m2 = 0.0;
  double coverage_final = 0.0;
  std::vector<std::pair<double, std::optional<double>>> time_to_coverage_s;  // (fraction, time)
  double path_length_m = 0.0;
  int bumper_events = 0;
  double bump_max_duration_s = 0.0;
  LatencySummary reflex_latency;
  std::size_t other_reflexes = 0;             // reflexes answering no bumper press (avoidance)
  std::optional<cera::AgentCounts> counts;    // nothing if the agent was never built
  VideoOutcome video;
  std::vector<std::string> warnings;          // MuJoCo's
  std::vector<ExpectationOutcome> expectations;  // the scenario's, in file order
};

// The warning for an episode whose CERA ran fewer than 90% of the cycles due (free-running
// modes on a machine too slow for them skip frames): nothing otherwise.
std::optional<std::string> cycle_shortfall(std::uint64_t cycles, std::uint64_t cycles_due);

// metrics.json: the fields in a fixed order, two-space indentation, a final newline. Only
// "wall_time_s" and the "video" object depend on the wall clock or on rendering.
std::string to_json(const EpisodeMetrics& metrics);

// The number at a dotted path of metrics.json ("bumper_events", "reflex_latency_ms.max",
// "counts.physical.evicted", "time_to_coverage_s.0.5"); nothing when it is null. Throws
// std::invalid_argument when the path names no number of the file.
std::optional<double> metric_value(std::string_view metrics_json, std::string_view path);
// Every path metric_value() takes (the numbers of metrics.json but the wall clock's).
std::vector<std::string> metric_paths();

}  // namespace experiments

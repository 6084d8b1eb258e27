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

// How right the robot's map is, cell by cell, against a ground truth finer than the map (so
// that a map cell's centre falls clearly inside or outside a wall). A known-free map cell is
// right when the ground truth at its centre is free space reachable from the start, and false
// free otherwise (inside a wall or an obstacle, or free space the robot cannot reach, such as
// the outside of the building). A known-occupied cell is right when some ground-truth
// obstacle lies within one map cell of its centre (an echo's arc straddles the wall's face),
// and false occupied otherwise.
enum class MapCellVerdict : std::uint8_t { unknown, right_free, right_occupied, false_free, false_occupied };

struct MapQuality {
  double false_free_m2 = 0.0;
  double false_occupied_m2 = 0.0;
  std::optional<double> accuracy;   // right cells over known cells; nothing when none is known
  std::size_t known_cells = 0;
};

class MapQualityMeter {
 public:
  // `fine_truth`: the world's ground truth at a cell size well under the map's (episodes use
  // 0.025 m against the map's 0.1 m).
  MapQualityMeter(robots::GroundTruthGrid fine_truth, robots::Pose2D start);
  // With `verdicts`, also each map cell's verdict (row-major, the map's cells).
  MapQuality measure(const cera::OccupancyGrid& map, std::vector<MapCellVerdict>* verdicts = nullptr) const;

 private:
  robots::GroundTruthGrid truth_;
  cera::Pose2 odometry_origin_;     // the odometry frame in the world
};

// Dead reckoning against the ground truth: the distance between where odometry puts the robot
// (taken into the world through the start pose) and where it is.
class OdometryError {
 public:
  explicit OdometryError(robots::Pose2D start) : origin_{start.x, start.y, start.theta} {}
  void observe(const cera::Pose2& odometry, robots::Pose2D truth);
  double final_m() const { return final_m_; }
  double max_m() const { return max_m_; }

 private:
  cera::Pose2 origin_;
  double final_m_ = 0.0;
  double max_m_ = 0.0;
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
// (MotorCommand::stimulus_ms): a bumper press for the bump reflex, the sonar reading that showed
// the threat for the avoidance reflex. For each stimulus answered, the latency runs from the
// stimulus to the first such command applied.
struct ReflexLatencies {
  std::vector<double> bump_ms;                // one per answered press, in press order
  std::vector<TimeMs> answered_press_ms;      // the press each of bump_ms answers
  std::vector<double> avoidance_ms;           // one per answered sonar threat, in time order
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
  MapQuality map;                             // the final map against the ground truth
  double odometry_error_final_m = 0.0;
  double odometry_error_max_m = 0.0;
  std::vector<std::pair<double, std::optional<double>>> time_to_coverage_s;  // (fraction, time)
  double path_length_m = 0.0;
  int bumper_events = 0;
  double bump_max_duration_s = 0.0;
  LatencySummary reflex_latency;              // bump reflexes: bumper press to motor command
  LatencySummary avoidance_latency;           // avoidance reflexes: sonar reading to motor command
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

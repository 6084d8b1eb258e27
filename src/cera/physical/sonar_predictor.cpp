// Sensory predictor for one sonar transducer (paper 2.2, 2.5): the echo points of every sonar
// over the last memory_ms, kept in the odometry frame and so moved by the robot's own motion,
// predict what this transducer should read next. A reading far from the prediction is a
// mismatch. A stuck sonar on a moving robot repeats a value while its own earlier echo
// points, moved by odometry, predict a changing one, so it is caught within about a second
// of driving; a smooth approach to a wall never deviates.
//
// A remembered point predicts only a cone that looks the way it looked when the point was
// sensed (within the cone's half angle): a reading is the nearest surface anywhere in the
// cone, and walls answer only near their normal, so the point on the axis is not where the
// echo came from and, seen from another direction, predicts wrongly. A missing echo counts
// only against points sensed looking in the same direction (kSameDirectionRad): turning a
// cone off a wall's normal silences it; a sonar that stops hearing what it heard looking the
// same way has dropped out.
//
// Own echoes predict the next reading, so a sonar stuck while the robot backs away from what
// it sees confirms itself scan after scan. A reading repeated exactly while the transducer
// has moved along its axis is therefore a mismatch of its own: a surface that answers (near
// its normal) would have come nearer or gone farther by most of that distance. Real echoes,
// noisy, never repeat exactly over such a distance; a robot driving beside a wall does not
// move along a side sonar's axis.
#include <algorithm>
#include <cmath>
#include <vector>
#include <limits>
#include <optional>
#include <string>

#include "cera/physical_layer.hpp"
#include "physical/physical_support.hpp"
#include "physical/sonar_geometry.hpp"

namespace cera {

namespace {

// At most one mismatch per transducer in this time: one surprise is enough to draw attention.
constexpr cranium::TimeMs kMismatchRefractoryMs = 500;
// "The same direction" for a missing echo: odometry heading noise, not a turn.
constexpr double kSameDirectionRad = deg_to_rad(1.0);

struct EchoPoint {
  Vec2 odometry;         // odometry frame
  double looking = 0.0;  // the cone's direction when it was sensed, odometry frame
  cranium::TimeMs time_ms = 0;
  std::uint64_t scan = 0;
};

struct Prediction {
  double range = 0.0;  // from the transducer
  Vec2 point{0, 0};    // robot frame now
};

}  // namespace

// The first of a run of identical readings of this transducer: where it was taken from.
struct RepeatedReading {
  double range = 0.0;
  Vec2 sensor{0, 0};  // odometry frame
  double looking = 0.0;
};

struct SonarPredictor::State {
  physical::ConeTest cone{0.0, 0.0};  // the transducer's
  std::vector<EchoPoint> memory;  // in arrival order (roughly time order); walked for every reading
  std::optional<cranium::TimeMs> last_mismatch_ms;
  std::optional<RepeatedReading> repeated;
};

SonarPredictor::SonarPredictor(SonarTransducer transducer, int index, SonarPredictorConfig config)
    : SpecializedProcessor("sonar_predictor_" + std::to_string(index)),
      transducer_(transducer),
      index_(index),
      config_(config),
      state_(std::make_unique<State>()) {
  if (index_ < 0)
    physical::bad_input(name(),
                        "transducer index is " + std::to_string(index_) + "; expected >= 0");
  if (!(transducer_.cone_half_angle > 0.0 && transducer_.min_range < transducer_.max_range)) {
    physical::bad_input(name(),
                        "the transducer needs a cone half angle > 0 and min_range < max_range");
  }
  if (config_.memory_ms <= 0 || !(config_.min_deviation_m >= 0.0) ||
      !(config_.relative_deviation >= 0.0)) {
    physical::bad_input(
        name(), "config needs memory_ms > 0, min_deviation_m >= 0 and relative_deviation >= 0");
  }
  state_->cone = physical::ConeTest(transducer_.heading, transducer_.cone_half_angle);
}

SonarPredictor::~SonarPredictor() = default;

cranium::Ports SonarPredictor::ports() const {
  return {.inputs = {cranium::type_of<SonarSinglePercept>()},
          .queries = {},
          .outputs = {cranium::type_of<MismatchPercept>()}};
}

void SonarPredictor::process(cranium::ProcessorContext& ctx,
                             std::span<const cranium::ItemView> inputs) {
  State& s = *state_;
  const Vec2 sensor{transducer_.x, transducer_.y};

  // the nearest remembered point of an earlier scan inside this transducer's cone, sensed
  // looking within `same_way` of its direction, seen from `pose` (the odometry pose the new
  // reading was sensed from)
  const auto predict = [&](const Pose2& pose, std::uint64_t scan, double same_way) {
    std::optional<Prediction> best;
    const double looking = pose.theta + transducer_.heading;
    const double c = std::cos(pose.theta), sn = std::sin(pose.theta);  // once for every point
    for (const EchoPoint& e : s.memory) {
      if (e.scan >= scan || std::abs(wrap_angle(e.looking - looking)) > same_way) continue;
      const Vec2 local = pose.from_parent(e.odometry, c, sn);
      const Vec2 rel = local - sensor;
      const double range = rel.norm();
      if (range < transducer_.min_range || range > transducer_.max_range) continue;
      if (s.cone.outside(rel, range)) continue;
      if (!best || range < best->range) best = Prediction{range, local};
    }
    return best;
  };

  const auto by_time = [](const cranium::ContentItem& item) {
    return std::pair(physical::time_of(item), item.as<SonarSinglePercept>().scan);
  };
  for (const cranium::ItemView& v : physical::in_order(inputs, by_time)) {
    const SonarSinglePercept& p = v->as<SonarSinglePercept>();
    const cranium::TimeMs t = physical::time_of(*v);
    std::erase_if(s.memory, [&](const EchoPoint& e) { return e.time_ms < t - config_.memory_ms; });

    if (p.transducer == index_) {
      const std::optional<Prediction> predicted =
          predict(p.sensed_from, p.scan, p.echo ? transducer_.cone_half_angle : kSameDirectionRad);
      const auto tolerance = [&](double range) {
        return std::max(config_.min_deviation_m, config_.relative_deviation * range);
      };
      // what a mismatch says was expected: a remembered point's range, or for a repeated
      // reading, the same surface after the transducer's move along its axis
      std::optional<Prediction> surprise;
      if (predicted && (!p.echo || std::abs(p.range_m - predicted->range) > tolerance(predicted->range))) {
        surprise = predicted;  // a missing echo where something is expected deviates too
      }
      const Vec2 sensor_now = p.sensed_from.to_parent(sensor);
      const double looking_now = p.sensed_from.theta + transducer_.heading;
      if (p.echo && s.repeated && p.range_m == s.repeated->range) {
        const Vec2 axis{std::cos(s.repeated->looking), std::sin(s.repeated->looking)};
        const double along = (sensor_now - s.repeated->sensor).dot(axis);
        if (!surprise && std::abs(along) > 2.0 * tolerance(p.range_m)) {
          const double expected = p.range_m - along;
          surprise = Prediction{expected, physical::sonar_point(sensor, transducer_.heading, std::max(expected, 0.0))};
          s.repeated.reset();  // the next report needs as long a run again
        }
      } else if (p.echo) {
        s.repeated = RepeatedReading{p.range_m, sensor_now, looking_now};
      } else {
        s.repeated.reset();
      }
      const bool cooling = s.last_mismatch_ms && t - *s.last_mismatch_ms < kMismatchRefractoryMs;
      if (surprise && !cooling) {
        MismatchPercept m;
        m.transducer = index_;
        m.predicted_m = surprise->range;
        m.measured_m = p.echo ? p.range_m : std::numeric_limits<double>::infinity();
        m.sensed_from = p.sensed_from;
        // J: where the surprise is: the measured point, or the expected one for a missing echo
        const Vec2 j = p.echo ? physical::sonar_point(sensor, transducer_.heading, p.range_m) : surprise->point;
        cranium::ContextIndex index;
        index.add_referent(to_referent(j)).set_time(t);
        ctx.post(std::move(m), physical::post_options(index, {v->id}));
        s.last_mismatch_ms = t;
      }
    }
    if (p.echo) {
      s.memory.push_back({p.sensed_from.to_parent(physical::reading_point(p)),
                          p.sensed_from.theta + p.sensor_heading, t, p.scan});
    }
  }
}

}  // namespace cera

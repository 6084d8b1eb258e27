// Sonar sensor preprocessor (paper 2.2, 2.4, figure 15): a raw echo plus the transducer's
// pose and the proprioceptive state -> a J-indexed sonar single percept.
#include <cmath>
#include <limits>
#include <string>

#include "cera/physical_layer.hpp"
#include "physical/physical_support.hpp"
#include "physical/sonar_geometry.hpp"

namespace cera {

namespace {

void check_transducer(const std::string& processor, const SonarTransducer& t, std::size_t i) {
  const std::string which = "sonar transducer " + std::to_string(i);
  for (const double value : {t.x, t.y, t.heading}) {
    if (!std::isfinite(value)) physical::bad_input(processor, which + " has a non-finite pose");
  }
  if (!(t.cone_half_angle > 0.0 && t.cone_half_angle < kPi / 2)) {
    physical::bad_input(processor, which + " has cone half angle " +
                                       std::to_string(t.cone_half_angle) +
                                       "; expected a value in (0, pi/2)");
  }
  if (!(t.min_range >= 0.0 && t.min_range < t.max_range && std::isfinite(t.max_range))) {
    physical::bad_input(processor, which + " has ranges [" + std::to_string(t.min_range) + ", " +
                                       std::to_string(t.max_range) +
                                       "]; expected 0 <= min_range < max_range, finite");
  }
}

}  // namespace

SonarPreprocessor::SonarPreprocessor(std::vector<SonarTransducer> transducers)
    : SpecializedProcessor("sonar_preprocessor"), transducers_(std::move(transducers)) {
  if (transducers_.empty()) physical::bad_input(name(), "needs at least one sonar transducer");
  for (std::size_t i = 0; i < transducers_.size(); ++i)
    check_transducer(name(), transducers_[i], i);
}

cranium::Ports SonarPreprocessor::ports() const {
  return {.inputs = {cranium::type_of<RawSonarEcho>()},
          .queries = {cranium::type_of<BodyState>()},
          .outputs = {cranium::type_of<SonarSinglePercept>()}};
}

void SonarPreprocessor::process(cranium::ProcessorContext& ctx,
                                std::span<const cranium::ItemView> inputs) {
  const auto by_time = [](const cranium::ContentItem& item) {
    const RawSonarEcho& raw = item.as<RawSonarEcho>();
    return std::pair(raw.time_ms, raw.transducer);
  };
  // the body states, read once for every input (a round's posts are not seen before its end)
  const std::vector<cranium::ItemView> bodies = ctx.items<BodyState>();
  physical::SensingPoses poses(bodies);
  for (const cranium::ItemView& v : physical::in_order(inputs, by_time)) {
    const RawSonarEcho& raw = v->as<RawSonarEcho>();
    const std::string source = "raw_sonar_echo #" + std::to_string(v->id);
    if (raw.transducer < 0 || static_cast<std::size_t>(raw.transducer) >= transducers_.size()) {
      physical::bad_input(name(), source + " names transducer " + std::to_string(raw.transducer) +
                                      "; expected 0.." + std::to_string(transducers_.size() - 1));
    }
    if (std::isnan(raw.range_m) || raw.range_m < 0.0) {
      physical::bad_input(name(), source + " has range " + std::to_string(raw.range_m) +
                                      "; expected a range >= 0 or +infinity (no echo)");
    }
    const SonarTransducer& t = transducers_[static_cast<std::size_t>(raw.transducer)];

    SonarSinglePercept p;
    p.transducer = raw.transducer;
    p.echo = std::isfinite(raw.range_m) && raw.range_m >= t.min_range;
    p.range_m = p.echo ? raw.range_m : std::numeric_limits<double>::infinity();
    p.sensor_position = {t.x, t.y};
    p.sensor_heading = t.heading;
    p.cone_half_angle = t.cone_half_angle;
    p.max_range = t.max_range;
    p.sensed_from = poses.at(raw.time_ms);
    p.scan = raw.scan;

    // J: the echo point (the axis at max range without echo) and the cone's edges there
    const double r = p.echo ? p.range_m : t.max_range;
    cranium::ContextIndex index = physical::extent_index(
        physical::sonar_point(p.sensor_position, t.heading, r),
        physical::sonar_point(p.sensor_position, t.heading + t.cone_half_angle, r),
        physical::sonar_point(p.sensor_position, t.heading - t.cone_half_angle, r), raw.time_ms);
    index.set(physical::kRange, r);
    ctx.post(std::move(p), physical::post_options(index, {v->id}));
  }
}

}  // namespace cera

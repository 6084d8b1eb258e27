// The proprioception module (paper 2.4): raw odometry -> the body's own state.
#include <cmath>
#include <string>

#include "cera/physical_layer.hpp"
#include "physical/physical_support.hpp"

namespace cera {

ProprioceptionModule::ProprioceptionModule() : SpecializedProcessor("proprioception") {}

cranium::Ports ProprioceptionModule::ports() const {
  return {.inputs = {cranium::type_of<RawOdometry>()},
          .queries = {},
          .outputs = {cranium::type_of<BodyState>()}};
}

void ProprioceptionModule::process(cranium::ProcessorContext& ctx,
                                   std::span<const cranium::ItemView> inputs) {
  const auto by_time = [](const cranium::ContentItem& item) {
    return item.as<RawOdometry>().time_ms;
  };
  for (const cranium::ItemView& v : physical::in_order(inputs, by_time)) {
    const RawOdometry& raw = v->as<RawOdometry>();
    for (const double value : {raw.pose.x, raw.pose.y, raw.pose.theta, raw.v, raw.w}) {
      if (!std::isfinite(value)) {
        physical::bad_input(name(),
                            "raw_odometry #" + std::to_string(v->id) + " at " +
                                std::to_string(raw.time_ms) +
                                " ms has a non-finite pose or velocity; expected finite values");
      }
    }
    BodyState body;
    body.pose = {raw.pose.x, raw.pose.y, wrap_angle(raw.pose.theta)};
    body.v = raw.v;
    body.w = raw.w;
    body.time_ms = raw.time_ms;
    // J: the robot's own place in its own frame, at the odometry's time
    cranium::ContextIndex index;
    index.add_referent({0.0, 0.0, 0.0}).set_time(raw.time_ms);
    ctx.post(std::move(body), physical::post_options(index, {v->id}));
  }
}

}  // namespace cera

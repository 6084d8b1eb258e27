// Bumper sensor preprocessor (paper 3.1, figures 11-12): a panel press or release -> a bumper
// single percept J-indexed by equation 3.
#include <string>

#include "cera/physical_layer.hpp"
#include "physical/bumper_geometry.hpp"
#include "physical/physical_support.hpp"

namespace cera {

BumperPreprocessor::BumperPreprocessor(std::vector<BumperPanel> panels)
    : SpecializedProcessor("bumper_preprocessor"), panels_(std::move(panels)) {
  if (panels_.empty()) physical::bad_input(name(), "needs at least one bumper panel");
  physical::check_panels(name(), panels_);
}

cranium::Ports BumperPreprocessor::ports() const {
  return {.inputs = {cranium::type_of<RawBumperContact>()},
          .queries = {cranium::type_of<BodyState>()},
          .outputs = {cranium::type_of<BumperSinglePercept>()}};
}

void BumperPreprocessor::process(cranium::ProcessorContext& ctx,
                                 std::span<const cranium::ItemView> inputs) {
  const auto by_time = [](const cranium::ContentItem& item) {
    return item.as<RawBumperContact>().time_ms;
  };
  // the body states, read once for every input (a round's posts are not seen before its end)
  const std::vector<cranium::ItemView> bodies = ctx.items<BodyState>();
  physical::SensingPoses poses(bodies);
  for (const cranium::ItemView& v : physical::in_order(inputs, by_time)) {
    const RawBumperContact& raw = v->as<RawBumperContact>();
    const BumperPanel& panel = panels_[physical::panel_slot(
        name(), panels_, raw.panel, "raw_bumper_contact #" + std::to_string(v->id))];

    BumperSinglePercept p;
    p.panel = panel.index;
    p.front = panel.front;
    p.pressed = raw.pressed;
    p.angle = panel.angle;
    p.radius = panel.radius;
    p.sensed_from = poses.at(raw.time_ms);

    // equation 3, with the panel's extent as the left and right j-referents
    const cranium::ContextIndex index = physical::extent_index(
        physical::panel_referent(panel.radius, panel.angle),
        physical::panel_referent(panel.radius, physical::left_edge(panel)),
        physical::panel_referent(panel.radius, physical::right_edge(panel)), raw.time_ms);
    ctx.post(std::move(p), physical::post_options(index, {v->id}));
  }
}

}  // namespace cera

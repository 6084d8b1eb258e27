// The bump reflex (loop a, paper figure 4): a bumper complex percept -> an evasive simple
// behavior, with no upper layer involved: back away from the contact, then turn away from it.
#include <cmath>
#include <string>

#include "cera/physical_layer.hpp"
#include "physical/physical_support.hpp"
#include "physical/proximity.hpp"

namespace cera {

BumpReflex::BumpReflex(BumpReflexConfig config)
    : SpecializedProcessor("bump_reflex"), config_(config) {
  if (!(config_.back_off_m >= 0.0 && config_.turn_deg >= 0.0 && config_.speed > 0.0)) {
    physical::bad_input(name(), "config needs back_off_m >= 0, turn_deg >= 0 and speed > 0");
  }
}

cranium::Ports BumpReflex::ports() const {
  return {.inputs = {cranium::type_of<BumperComplexPercept>()},
          .queries = {},
          .outputs = {cranium::type_of<SimpleBehavior>()}};
}

void BumpReflex::process(cranium::ProcessorContext& ctx,
                         std::span<const cranium::ItemView> inputs) {
  const auto by_time = [](const cranium::ContentItem& item) { return physical::time_of(item); };
  for (const cranium::ItemView& v : physical::in_order(inputs, by_time)) {
    const BumperComplexPercept& contact = v->as<BumperComplexPercept>();
    const double middle = wrap_angle(contact.right_angle +
                                     wrap_angle(contact.left_angle - contact.right_angle) / 2.0);

    SimpleBehavior b;
    b.kind = SimpleBehaviorKind::evade_bump;
    b.priority = BehaviorPriority::reflex;
    // back_off_m is the distance to reverse: a front contact backs up, a rear one drives forward
    b.back_off_m = contact.front ? config_.back_off_m : -config_.back_off_m;
    // the side is the robot's side (sign of y), for either array: contact on the left -> turn right
    b.turn_rad = physical::turn_away_from(middle, deg_to_rad(config_.turn_deg));
    b.speed = config_.speed;
    b.stimulus_ms = physical::time_of(*v);
    b.planned_from = contact.sensed_from;  // its CI-index is in the robot frame of the contact

    // CI-index: where it ends, in the robot frame of the contact: backed off, then turned
    const cranium::ContextIndex index = physical::place_index({-b.back_off_m, 0.0, b.turn_rad});
    ctx.post(std::move(b), physical::post_options(index, {v->id}, 1.0));
  }
}

}  // namespace cera

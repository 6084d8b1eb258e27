// The action preprocessor (paper 2.2, 2.4, figure 8): an atomic action -> a single action,
// with the moment it was planned and the proprioceptive state it was planned from.
#include <algorithm>
#include <optional>

#include "cera/physical_layer.hpp"
#include "physical/physical_support.hpp"

namespace cera {

ActionPreprocessor::ActionPreprocessor() : SpecializedProcessor("action_preprocessor") {}

cranium::Ports ActionPreprocessor::ports() const {
  return {.inputs = {cranium::type_of<AtomicAction>()},
          .queries = {cranium::type_of<BodyState>()},
          .outputs = {cranium::type_of<SingleAction>()}};
}

void ActionPreprocessor::process(cranium::ProcessorContext& ctx,
                                 std::span<const cranium::ItemView> inputs) {
  const std::vector<cranium::ItemView> bodies = ctx.items<BodyState>();
  const std::optional<cranium::ItemView> latest = physical::latest_body_state(bodies);  // one read of them

  // commit order: the planner posted a behavior's steps in sequence
  const auto by_id = [](const cranium::ContentItem& item) { return item.id; };
  for (const cranium::ItemView& v : physical::in_order(inputs, by_id)) {
    // the body state the planner computed the angles from (named in the provenance), else the
    // latest one: the action's angles are relative to that pose
    const cranium::ItemView* body = nullptr;
    for (const cranium::ItemView& b : bodies) {
      if (std::find(v->provenance.begin(), v->provenance.end(), b->id) != v->provenance.end())
        body = &b;
    }
    if (!body && latest) body = &*latest;

    SingleAction s;
    s.action = v->as<AtomicAction>();
    s.planned_ms = v->created_ms;
    if (body) {
      const BodyState& state = (*body)->as<BodyState>();
      s.planned_pose = state.pose;
      s.planned_v = state.v;
      s.planned_w = state.w;
    }
    std::vector<cranium::ItemId> provenance{v->id};
    if (body) provenance.push_back((*body)->id);
    ctx.post(std::move(s), physical::post_options(v->index, std::move(provenance), v->salience));
  }
}

}  // namespace cera

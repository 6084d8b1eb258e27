#pragma once
// The scenario's scripted events during an episode. Those on the world and the sensors run on
// the physics thread, scheduled on the physics loop (before the step at their time senses);
// changes of a model parameter reach the model at its first core step at or after their time:
// the model is built again from its factory with the new parameters (a cognitive model has no
// other way to take a parameter; its internal state starts afresh). Each event writes one
// trace line when it happens:
//   {"t":<ms>,"ws":"episode","ev":"scripted","do":"<element>",<its attributes, as text>}
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cera/cognitive_model.hpp"
#include "cranium/trace.hpp"
#include "experiments/scenario.hpp"
#include "robots/physics_loop.hpp"

namespace experiments::detail {

bool changes_model(const ScriptedEvent& event);  // a set event on model.params.*
std::string model_param_name(const ScriptedEvent& event);

// A model built from its factory: what it ran with (the defaults it read too) and the given
// parameters it never read (errors for the caller to report). The factory's own
// std::invalid_argument passes through.
struct BuiltModel {
  std::unique_ptr<cera::CognitiveModel> model;
  std::map<std::string, double> used;
  std::vector<std::string> unread;
};
BuiltModel build_model(const cera::ModelInfo& info, const std::map<std::string, double>& params, cranium::Random random);
// The model's stream of the episode's generator: "cognitive_model", and for the model rebuilt
// by a scripted change at t, "cognitive_model@<t ms>".
cranium::Random model_random(std::uint64_t seed, std::optional<cranium::TimeMs> rebuilt_at = std::nullopt);

// Does `event` to `simulation` (physics thread). Throws std::invalid_argument for a value the
// simulation refuses and std::out_of_range for an obstacle the world does not have.
void apply_event(const ScriptedEvent& event, robots::Simulation& simulation);

// Schedules every event that does not change the model; each traces itself into `trace`.
void schedule_events(const std::vector<ScriptedEvent>& events, robots::PhysicsLoop& loop, cranium::TraceSink& trace);

// The scenario's model, rebuilt with new parameters as its scripted changes come due.
class ScriptedModel final : public cera::CognitiveModel {
 public:
  ScriptedModel(const cera::ModelInfo& info, std::map<std::string, double> params, std::uint64_t seed,
                std::vector<ScriptedEvent> changes, std::unique_ptr<cera::CognitiveModel> first);
  // Where the changes are traced; set before the first step.
  void set_trace(cranium::TraceSink* trace) { trace_ = trace; }

  cera::CoreCommands step(const cera::CoreInput& input) override;
  std::vector<std::pair<std::string, double>> state() const override { return model_->state(); }

 private:
  const cera::ModelInfo& info_;
  std::map<std::string, double> params_;
  std::uint64_t seed_;
  std::vector<ScriptedEvent> changes_;        // not yet applied, in time order
  std::unique_ptr<cera::CognitiveModel> model_;
  cranium::TraceSink* trace_ = nullptr;
};

}  // namespace experiments::detail

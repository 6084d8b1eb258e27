#include "episode_events.hpp"

#include <algorithm>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "scenario_lists.hpp"
#include "scenario_parameters.hpp"
#include "scenario_values.hpp"

namespace experiments::detail {

namespace {

constexpr std::string_view kModelParamsPrefix = "model.params.";
constexpr const char* kModelStream = "cognitive_model";

void add_once(std::vector<int>& list, int index) {
  if (std::find(list.begin(), list.end(), index) == list.end()) list.push_back(index);
}

void remove(std::vector<int>& list, int index) { list.erase(std::remove(list.begin(), list.end(), index), list.end()); }

void trace_event(const ScriptedEvent& event, cranium::TimeMs now, cranium::TraceSink& trace) {
  const ListItemXml item = event_item(event);
  nlohmann::ordered_json line{{"t", now}, {"ws", "episode"}, {"ev", "scripted"}, {"do", item.element}};
  for (const auto& [name, value] : item.attributes) {
    if (name != "at_s") line[name] = value;
  }
  trace.write_line(line.dump());
}

}  // namespace

bool changes_model(const ScriptedEvent& e) { return e.action == EventAction::set && e.path.starts_with(kModelParamsPrefix); }

std::string model_param_name(const ScriptedEvent& e) { return e.path.substr(kModelParamsPrefix.size()); }

BuiltModel build_model(const cera::ModelInfo& info, const std::map<std::string, double>& params, cranium::Random random) {
  cera::ModelParams given(params);
  cera::ModelContext ctx{given, random};
  BuiltModel out;
  out.model = info.factory(ctx);
  out.used = given.used();
  out.unread = given.unread();
  return out;
}

cranium::Random model_random(std::uint64_t seed, std::optional<cranium::TimeMs> rebuilt_at) {
  const cranium::Random episode(seed);
  if (!rebuilt_at) return episode.stream(kModelStream);
  return episode.stream(std::string(kModelStream) + "@" + std::to_string(*rebuilt_at));
}

void apply_event(const ScriptedEvent& e, robots::Simulation& sim) {
  robots::NoiseConfig noise = sim.noise();
  switch (e.action) {
    case EventAction::set: {
      if (changes_model(e)) throw std::logic_error("apply_event: a model parameter is the model's to change");
      Scenario scratch;
      scratch.noise = noise;
      find_parameter(e.path)->set(scratch, e.value, SetContext{{}, cera::ModelRegistry::builtin()});
      noise = scratch.noise;
      break;
    }
    case EventAction::kill_sonar: add_once(noise.sonar.dead, e.index); break;
    case EventAction::stick_sonar: add_once(noise.sonar.stuck, e.index); break;
    case EventAction::revive_sonar:
      remove(noise.sonar.dead, e.index);
      remove(noise.sonar.stuck, e.index);
      break;
    case EventAction::kill_bumper: add_once(noise.bumper.dead_panels, e.index); break;
    case EventAction::revive_bumper: remove(noise.bumper.dead_panels, e.index); break;
    case EventAction::drop_obstacle: sim.place_obstacle(e.index, e.pose); return;
    case EventAction::park_obstacle: sim.park_obstacle(e.index); return;
    case EventAction::push: sim.push(e.fx, e.fy, e.duration_ms); return;
  }
  sim.set_noise(noise);
}

void schedule_events(const std::vector<ScriptedEvent>& events, robots::PhysicsLoop& loop, cranium::TraceSink& trace) {
  for (const ScriptedEvent& e : events) {
    if (changes_model(e)) continue;
    loop.schedule(e.at_ms, [&e, &trace](robots::Simulation& sim) {
      apply_event(e, sim);
      trace_event(e, sim.time_ms(), trace);
    });
  }
}

ScriptedModel::ScriptedModel(const cera::ModelInfo& info, std::map<std::string, double> params, std::uint64_t seed,
                             std::vector<ScriptedEvent> changes, std::unique_ptr<cera::CognitiveModel> first)
    : info_(info), params_(std::move(params)), seed_(seed), changes_(std::move(changes)), model_(std::move(first)) {
  std::stable_sort(changes_.begin(), changes_.end(),
                   [](const ScriptedEvent& a, const ScriptedEvent& b) { return a.at_ms < b.at_ms; });
}

cera::CoreCommands ScriptedModel::step(const cera::CoreInput& input) {
  bool changed = false;
  while (!changes_.empty() && changes_.front().at_ms <= input.now_ms) {
    const ScriptedEvent& e = changes_.front();
    params_[model_param_name(e)] = parse_number(e.value, NumberRange::any());  // checked when read
    if (trace_) trace_event(e, input.now_ms, *trace_);
    changes_.erase(changes_.begin());
    changed = true;
  }
  if (changed) model_ = build_model(info_, params_, model_random(seed_, input.now_ms)).model;
  return model_->step(input);
}

}  // namespace experiments::detail

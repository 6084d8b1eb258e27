// The mission goal "explore": one explore_towards mission behavior at a time, towards the focus
// of attention when the core layer sets one (loop c), else towards the most active novelty
// (loop b, the null model's case).
#include <algorithm>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "cera/mission_layer.hpp"
#include "mission/inputs.hpp"

namespace cera {

namespace {

// A novelty near a target that could not be reached, or that was just reached, is passed over
// for this long (frontier blacklisting, Yamauchi 1997): going back shows nothing new, and the
// map may open a way to a failed one later.
constexpr cranium::TimeMs kVisitedTargetMemoryMs = 30000;

struct Candidate {
  OdometryPoint target;
  bool from_attention = false;
  std::optional<cranium::ItemId> novelty;
};

}  // namespace

struct ExplorationBehaviorGenerator::State {
  struct Current {
    OdometryPoint target;
    bool from_attention = false;
    cranium::TimeMs posted_ms = 0;
    cranium::ItemId id = 0;  // known once the workspace has committed it
  };
  struct Finished {
    OdometryPoint target;
    cranium::TimeMs at_ms = 0;
  };
  std::optional<Current> current;    // empty: none alive
  std::optional<Finished> finished;  // the last one that completed or failed
  std::vector<Finished> visited;     // recent ends, completed or failed
};

ExplorationBehaviorGenerator::ExplorationBehaviorGenerator(ExplorationConfig config)
    : SpecializedProcessor("exploration_behavior_generator"), config_(config), state_(std::make_unique<State>()) {
  if (!(std::isfinite(config_.retarget_distance_m) && config_.retarget_distance_m >= 0.0)) {
    throw std::invalid_argument("ExplorationConfig: retarget_distance_m must not be negative");
  }
  if (config_.min_behavior_ms < 0) throw std::invalid_argument("ExplorationConfig: min_behavior_ms must not be negative");
}

ExplorationBehaviorGenerator::~ExplorationBehaviorGenerator() = default;

cranium::Ports ExplorationBehaviorGenerator::ports() const {
  // Map percepts are only a heartbeat: the focus of attention is re-read at least that often.
  return {{cranium::type_of<NoveltyPercept>(), cranium::type_of<MissionStatus>(), cranium::type_of<MapPercept>()},
          {cranium::type_of<MissionBehavior>()},
          {cranium::type_of<MissionBehavior>()}};
}

void ExplorationBehaviorGenerator::process(cranium::ProcessorContext& ctx, std::span<const cranium::ItemView> inputs) {
  State& s = *state_;
  const cranium::TimeMs now = ctx.now();

  // Which item is the behavior in hand: the newest one this processor posted.
  if (s.current && s.current->id == 0) {
    for (const cranium::ItemView& v : ctx.items<MissionBehavior>()) {
      if (v->producer == name() && v->as<MissionBehavior>().target == s.current->target) {
        s.current->id = v->id;
        break;
      }
    }
  }

  // What became of it.
  for (const cranium::ItemView& v : mission::inputs_of<MissionStatus>(inputs)) {
    const MissionStatus& status = v->as<MissionStatus>();
    if (!s.current || status.outcome == BehaviorOutcome::started) continue;
    const bool ours = s.current->id != 0 ? status.mission_behavior == s.current->id
                                         : status.target == s.current->target;
    if (!ours) continue;  // an older behavior's news
    s.finished = State::Finished{s.current->target, now};
    s.visited.push_back(*s.finished);
    s.current.reset();
  }
  std::erase_if(s.visited, [&](const State::Finished& f) { return now - f.at_ms >= kVisitedTargetMemoryMs; });

  // The candidate target: the focus of attention, else the most active fresh novelty.
  // A focus where a behavior has just ended (reached, or failed to reach) says nothing new
  // until the model moves it: meanwhile the mission goes on with its own novelty.
  const auto recently_ended = [&](const OdometryPoint& target) {
    return std::any_of(s.visited.begin(), s.visited.end(), [&](const State::Finished& f) {
      return (f.target - target).norm() <= config_.retarget_distance_m;
    });
  };
  std::optional<Candidate> candidate;
  const std::optional<cranium::ContextCommand> command = ctx.context();
  const std::optional<OdometryPoint> focus =
      command && command->target.primary() ? std::optional(referent_in<OdometryFrame>(command->target)) : std::nullopt;
  if (focus && !recently_ended(*focus)) {
    candidate = Candidate{*focus, true, std::nullopt};
  } else {
    double best = -1.0;
    for (const cranium::ItemView& v : ctx.items<NoveltyPercept>()) {  // newest first: ties go to the newest
      const NoveltyPercept& n = v->as<NoveltyPercept>();
      // Found before the last behavior ended, it may point where that one just went.
      if (s.finished && v->created_ms <= s.finished->at_ms) continue;
      if (recently_ended(n.target) || v.activation <= best) continue;
      best = v.activation;
      candidate = Candidate{n.target, false, v->id};
    }
  }
  if (!candidate) return;

  if (s.current) {
    // Novelty-driven behaviors run to the end (no thrashing between equal novelties); the focus
    // of attention takes over when it has moved far enough, and not too often.
    const bool moved = (candidate->target - s.current->target).norm() > config_.retarget_distance_m;
    if (!candidate->from_attention || !moved || now - s.current->posted_ms < config_.min_behavior_ms) return;
  }

  MissionBehavior behavior;
  behavior.kind = MissionBehaviorKind::explore_towards;
  behavior.target = candidate->target;
  behavior.from_attention = candidate->from_attention;
  cranium::PostOptions options;
  options.index = index_at(behavior.target);
  options.index.set_time(now);
  if (candidate->novelty) options.provenance = {*candidate->novelty};
  ctx.post(behavior, std::move(options));
  s.current = State::Current{candidate->target, candidate->from_attention, now, 0};
}

}  // namespace cera

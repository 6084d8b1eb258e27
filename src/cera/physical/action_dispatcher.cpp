// The CERA action dispatcher (paper 2.1, 2.4): the execution queue of single actions.
//  - order: behavior priority (reflex > avoidance > mission), then arrival, then step;
//  - a new behavior supersedes a live one of the same priority and preempts a running one of
//    lower priority; lower-priority behaviors wait;
//  - a behavior whose first action was planned more than max_queue_ms before it could start
//    is aborted (stale);
//  - odometry (body state) closes the loop on each action's angle or distance, and every
//    command passes the safety limits (motion_control.hpp).
// Body state arrives every cycle and is the dispatcher's tick; new single actions also make it
// act at once, so a reflex reaches the motors in the cycle its stimulus was sensed.
#include <algorithm>
#include <deque>
#include <map>
#include <optional>
#include <vector>

#include "cera/physical_layer.hpp"
#include "physical/motion_control.hpp"
#include "physical/physical_support.hpp"
#include "physical/proximity.hpp"

namespace cera {

namespace {

using physical::Command;

constexpr std::size_t kRememberedEnded = 256;  // ended behaviors whose late actions are dropped

struct Queued {
  cranium::ItemId id = 0;  // the single action's item
  SingleAction single;
  cranium::ContextIndex index;
  Pose2 planned_from;          // the pose its index's robot frame is
  std::uint64_t arrival = 0;  // its behavior's arrival

  cranium::ItemId behavior() const { return single.action.behavior; }
};

struct BehaviorEntry {
  cranium::ItemId origin = 0;  // its id in the workspace that made it
  cranium::ItemId mission = 0;
  SimpleBehaviorKind kind = SimpleBehaviorKind::stop;
  BehaviorPriority priority = BehaviorPriority::mission;
  cranium::ContextIndex index;
  Pose2 planned_from;          // the pose its index's robot frame is
  std::uint64_t arrival = 0;
  bool started = false;
};

struct Running {
  Queued q;
  physical::ActionTracker tracker;
  cranium::TimeMs scheduled_ms = 0;
  Command last;
  bool clipped = false;  // clipping changed a command at some tick
};

int rank(BehaviorPriority p) { return static_cast<int>(p); }

// What the dispatcher knows of a new behavior: from its item, looked up by id.
BehaviorEntry describe(cranium::ItemId behavior, BehaviorPriority priority,
                       const std::vector<cranium::ItemView>& behavior_items) {
  BehaviorEntry e;
  e.origin = behavior;
  e.priority = priority;
  for (const cranium::ItemView& b : behavior_items) {
    if (b->id != behavior) continue;
    const SimpleBehavior& sb = b->as<SimpleBehavior>();
    e.kind = sb.kind;
    e.mission = sb.mission_behavior;
    e.index = b->index;
    e.planned_from = sb.planned_from;
    // a copy forwarded from another workspace names its original as its only provenance
    if (b->provenance.size() == 1 &&
        cranium::workspace_of(b->provenance[0]) != cranium::workspace_of(b->id)) {
      e.origin = b->provenance[0];
    }
  }
  return e;
}

}  // namespace

struct ActionDispatcher::State {
  std::vector<Queued> queue;  // sorted: priority, arrival, step
  std::optional<Running> running;
  std::map<cranium::ItemId, BehaviorEntry> behaviors;  // live: running or queued, by local id
  std::deque<cranium::ItemId> ended;
  std::optional<BodyState> body;
  std::uint64_t arrivals = 0;
  cranium::TimeMs max_queue_ms = 0;  // from the config

  // what one invocation works with
  cranium::ProcessorContext* ctx = nullptr;
  cranium::TimeMs now = 0;

  Pose2 pose() const { return body ? body->pose : Pose2{}; }

  void record(const Queued& q, DispatchOutcome outcome, cranium::TimeMs scheduled, Command c) {
    DispatchRecord r;
    r.single_action = q.id;
    r.behavior = q.behavior();
    r.kind = q.single.action.kind;
    r.outcome = outcome;
    r.planned_ms = q.single.planned_ms;
    r.scheduled_ms = scheduled;
    r.v = c.v;
    r.w = c.w;
    r.clipped = c.clipped;
    cranium::ContextIndex index = q.index;
    index.set_time(now);
    ctx->post(std::move(r), physical::post_options(index, {q.id}));
  }

  void status(cranium::ItemId behavior, BehaviorOutcome outcome) {
    const BehaviorEntry& e = behaviors.at(behavior);
    BehaviorStatus st;
    st.behavior = e.origin;
    st.mission_behavior = e.mission;
    st.kind = e.kind;
    st.outcome = outcome;
    st.planned_from = e.planned_from;
    cranium::ContextIndex index = e.index;
    index.set_time(now);
    ctx->post(std::move(st), physical::post_options(index, {behavior}));
  }

  void forget(cranium::ItemId behavior) {
    behaviors.erase(behavior);
    ended.push_back(behavior);
    if (ended.size() > kRememberedEnded) ended.pop_front();
  }

  // Drops a live behavior: its running action and its queued ones, each with a record.
  void drop(cranium::ItemId behavior, DispatchOutcome why, BehaviorOutcome outcome) {
    if (running && running->q.behavior() == behavior) {
      record(running->q, why, running->scheduled_ms,
             {running->last.v, running->last.w, running->clipped});
      running.reset();
    }
    for (const Queued& q : queue) {
      if (q.behavior() == behavior)
        record(q, why, why == DispatchOutcome::aborted_stale ? now : 0, {});
    }
    std::erase_if(queue, [&](const Queued& q) { return q.behavior() == behavior; });
    status(behavior, outcome);
    forget(behavior);
  }

  // Queues a new single action; the first of a new behavior supersedes the live behavior of
  // its priority and preempts a running one of lower priority.
  void admit(const cranium::ItemView& v, std::vector<cranium::ItemView>& behavior_items) {
    Queued q{v->id, v->as<SingleAction>(), v->index, 0};
    const cranium::ItemId behavior = q.behavior();
    if (std::find(ended.begin(), ended.end(), behavior) != ended.end()) {
      record(q, DispatchOutcome::superseded, 0, {});  // a late step of a behavior that has ended
      return;
    }
    if (!behaviors.contains(behavior)) {
      if (behavior_items.empty()) behavior_items = ctx->items<SimpleBehavior>();
      BehaviorEntry e = describe(behavior, q.single.action.priority, behavior_items);
      e.arrival = arrivals++;
      std::vector<cranium::ItemId> same;
      for (const auto& [id, other] : behaviors) {
        if (other.priority == e.priority) same.push_back(id);
      }
      for (const cranium::ItemId id : same)
        drop(id, DispatchOutcome::superseded, BehaviorOutcome::preempted);
      if (running && rank(running->q.single.action.priority) < rank(e.priority)) {
        drop(running->q.behavior(), DispatchOutcome::preempted, BehaviorOutcome::preempted);
      }
      behaviors.emplace(behavior, e);
    }
    q.arrival = behaviors.at(behavior).arrival;
    queue.push_back(q);
    std::stable_sort(queue.begin(), queue.end(), [](const Queued& a, const Queued& b) {
      const AtomicAction& x = a.single.action;
      const AtomicAction& y = b.single.action;
      if (x.priority != y.priority) return rank(x.priority) > rank(y.priority);
      if (a.arrival != b.arrival) return a.arrival < b.arrival;
      return x.step < y.step;
    });
  }

  // Completes, starts or aborts actions until one is running (and not yet done) or none is left.
  template <class Done, class CommandFor>
  void advance(const Done& done, const CommandFor& command_for) {
    for (;;) {
      if (running && done(*running)) {
        const Running finished = *running;
        running.reset();
        record(finished.q, DispatchOutcome::completed, finished.scheduled_ms,
               {finished.last.v, finished.last.w, finished.clipped});
        const AtomicAction& a = finished.q.single.action;
        if (a.step + 1 >= a.steps) {
          status(a.behavior, BehaviorOutcome::completed);
          forget(a.behavior);
        }
        continue;
      }
      if (running || queue.empty()) return;
      const Queued next = queue.front();
      BehaviorEntry& behavior = behaviors.at(next.behavior());
      // an action waits in the queue until its behavior starts; the later steps of a started
      // behavior follow on from its earlier ones (a dropped behavior never resumes)
      if (!behavior.started && now - next.single.planned_ms > max_queue_ms) {
        drop(next.behavior(), DispatchOutcome::aborted_stale, BehaviorOutcome::aborted);
        continue;
      }
      queue.erase(queue.begin());
      running = Running{next, {next.single, pose()}, now, {}, false};
      running->last = done(*running) ? Command{} : command_for(*running);
      running->clipped = running->last.clipped;
      record(next, DispatchOutcome::started, now, running->last);
      if (!behavior.started) {
        behavior.started = true;
        status(next.behavior(), BehaviorOutcome::started);
      }
    }
  }
};

ActionDispatcher::ActionDispatcher(ActionDispatcherConfig config, MotorLimits limits,
                                   MotorSink motor)
    : SpecializedProcessor("action_dispatcher"),
      config_(config),
      limits_(limits),
      motor_(std::move(motor)),
      state_(std::make_unique<State>()) {
  if (!motor_) physical::bad_input(name(), "needs a motor sink");
  if (!(config_.max_queue_ms >= 0 && config_.max_speed > 0.0 && config_.max_turn_rate > 0.0 &&
        config_.stop_zone_m >= 0.0 && config_.slow_zone_m > config_.stop_zone_m &&
        config_.angle_tolerance_deg > 0.0 && config_.heading_gain >= 0.0 &&
        config_.rotate_gain > 0.0)) {
    physical::bad_input(
        name(),
        "config needs max_queue_ms >= 0, max_speed > 0, max_turn_rate > 0, "
        "0 <= stop_zone_m < slow_zone_m, angle_tolerance_deg > 0, heading_gain >= 0 "
        "and rotate_gain > 0");
  }
  if (!(limits_.max_speed > 0.0 && limits_.max_turn_rate > 0.0)) {
    physical::bad_input(name(), "motor limits need max_speed > 0 and max_turn_rate > 0");
  }
  state_->max_queue_ms = config_.max_queue_ms;
}

ActionDispatcher::~ActionDispatcher() = default;

cranium::Ports ActionDispatcher::ports() const {
  return {.inputs = {cranium::type_of<SingleAction>(), cranium::type_of<BodyState>()},
          .queries = {cranium::type_of<ObstacleComplexPercept>(), cranium::type_of<SimpleBehavior>()},
          .outputs = {cranium::type_of<DispatchRecord>(), cranium::type_of<BehaviorStatus>()}};
}

void ActionDispatcher::process(cranium::ProcessorContext& ctx,
                               std::span<const cranium::ItemView> inputs) {
  State& s = *state_;
  s.ctx = &ctx;
  s.now = ctx.now();

  // 1. the newest body state; new actions in arrival (commit) order
  std::vector<cranium::ItemView> actions;
  for (const cranium::ItemView& v : inputs) {
    if (!v->is<BodyState>()) {
      actions.push_back(v);
    } else if (const BodyState& b = v->as<BodyState>(); !s.body || b.time_ms >= s.body->time_ms) {
      s.body = b;
    }
  }
  std::sort(actions.begin(), actions.end(),
            [](const auto& a, const auto& b) { return a->id < b->id; });
  std::vector<cranium::ItemView> behavior_items;  // looked up once, when a new behavior arrives
  for (const cranium::ItemView& v : actions) s.admit(v, behavior_items);

  // 2. the control law, from where the robot is now and what is ahead of it
  const Pose2 pose = s.pose();
  // the nearest recent obstacles in the robot's lane and in its own path
  const physical::ObstaclesAhead ahead =
      physical::obstacle_ahead(config_.footprint, physical::recent_obstacles(ctx, pose).points);
  const auto done = [&](const Running& r) { return r.tracker.done(pose, config_); };
  const auto command_for = [&](const Running& r) {
    return physical::limit(r.tracker.command(pose, config_), r.q.single.action.priority,
                           ahead.lane_m, ahead.path_m, config_, limits_);
  };

  // 3. complete, start or abort actions; 4. this tick's motor command
  s.advance(done, command_for);
  MotorCommand out;
  out.issued_ms = s.now;
  if (s.running) {
    s.running->last = command_for(*s.running);
    s.running->clipped = s.running->clipped || s.running->last.clipped;
    out.v = s.running->last.v;
    out.w = s.running->last.w;
    out.stimulus_ms = s.running->q.single.action.stimulus_ms;
  }
  s.ctx = nullptr;
  motor_(out);
}

}  // namespace cera

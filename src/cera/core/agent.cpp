#include "cera/agent.hpp"

#include <algorithm>
#include <atomic>
#include <mutex>

#include "cera/frames.hpp"
#include "core/layers.hpp"
#include "cranium/json_writer.hpp"

namespace cera {

using cranium::ItemView;
using cranium::TimeMs;
using cranium::type_of;

namespace {

// Items of one type, oldest first (ids grow with commit order).
std::vector<ItemView> by_age(const cranium::Workspace& ws, cranium::ItemType type) {
  std::vector<ItemView> items = ws.items(type);
  std::sort(items.begin(), items.end(), [](const ItemView& a, const ItemView& b) { return a->id < b->id; });
  return items;
}

// A copy of a physical-layer item with its index in the odometry frame.
ItemView in_odometry_frame(const ItemView& v) {
  auto copy = std::make_shared<cranium::ContentItem>(*v.item);
  copy->index = odometry_index(*v.item);
  return ItemView{std::move(copy), v.activation};
}

std::optional<ItemView> newest(const cranium::Workspace& ws, cranium::ItemType type) {
  std::vector<ItemView> items = by_age(ws, type);
  if (items.empty()) return std::nullopt;
  return items.back();
}

template <class Frame>
cranium::ContextCommand context_command(const Attention& a, const Point<Frame>& target) {
  cranium::ContextCommand c;
  c.target = index_at(target);
  c.weights.location = a.location_weight;
  c.weights.time = a.time_weight;
  c.kernel.shape = cranium::Kernel::Shape::inverse;
  c.kernel.scale = a.kernel_scale_m;
  return c;
}

}  // namespace

struct CeraAgent::Impl {
  Impl(SensoryMotorServices s, CeraConfig c, std::unique_ptr<CognitiveModel> m, cranium::TraceSink* t)
      : services(s), config(std::move(c)), model(std::move(m)), trace(t) {
    if (!model) throw std::invalid_argument("CeraAgent needs a cognitive model");
    if (config.workers < 0) throw std::invalid_argument("CeraAgent: workers must be >= 0");
    if (config.workers == 0) executor = std::make_unique<cranium::SequentialExecutor>();
    else executor = std::make_unique<cranium::ThreadPoolExecutor>(static_cast<std::size_t>(config.workers));

    const detail::WorkspaceEnvironment env{clock, *executor, config.scheduling, trace, config.trace_events};
    physical = detail::build_physical_workspace(config.physical, config.mission.footprint, services, env,
                                                [this](const MotorCommand& cmd) { store_motor_command(cmd); });
    mission = detail::build_mission_workspace(config.mission, env);
    detail::link_layers(*physical, *mission);
    observe_counts();
  }

  // Counters kept as items are committed (observers run on the committing thread).
  void observe_counts() {
    physical->observe(type_of<SimpleBehavior>(), [this](const ItemView& v) {
      const SimpleBehaviorKind k = v->as<SimpleBehavior>().kind;
      if (k == SimpleBehaviorKind::evade_bump || k == SimpleBehaviorKind::avoid_obstacle) ++evasive_behaviors;
    });
    physical->observe(type_of<MismatchPercept>(), [this](const ItemView&) { ++mismatch_percepts; });
    physical->observe(type_of<DispatchRecord>(), [this](const ItemView& v) {
      const DispatchRecord& r = v->as<DispatchRecord>();
      if (r.outcome == DispatchOutcome::aborted_stale) ++stale_actions;
      if (r.outcome == DispatchOutcome::started) {
        std::lock_guard lock(motor_mutex);
        running_behavior = r.behavior;
      }
    });
    mission->observe(type_of<NoveltyPercept>(), [this](const ItemView&) { ++novelty_percepts; });
  }

  ~Impl() {
    // Free running: let in-flight invocations finish before the workspaces go.
    physical->wait_idle();
    mission->wait_idle();
  }

  void store_motor_command(const MotorCommand& cmd) {
    std::lock_guard lock(motor_mutex);
    pending_motor = cmd;
  }

  void post_sensory_data() {
    const Odometry odo = services.odometry.latest();
    if (odo.time_ms >= 0) {
      RawOdometry raw;
      raw.pose = {odo.x, odo.y, odo.theta};
      raw.v = odo.v;
      raw.w = odo.w;
      raw.time_ms = odo.time_ms;
      cranium::PostOptions o;
      o.index.set_time(odo.time_ms);
      physical->post(std::move(raw), std::move(o));
    }

    const SonarScan scan = services.sonar.latest();
    if (scan.time_ms >= 0 && scan.sequence != last_scan) {
      last_scan = scan.sequence;
      for (std::size_t i = 0; i < scan.range_m.size(); ++i) {
        RawSonarEcho raw;
        raw.transducer = static_cast<int>(i);
        raw.range_m = scan.range_m[i];
        raw.time_ms = scan.time_ms;
        raw.scan = scan.sequence;
        cranium::PostOptions o;
        o.index.set_time(scan.time_ms);
        physical->post(std::move(raw), std::move(o));
      }
    }

    for (const BumperContact& c : services.bumper.take_events()) {
      RawBumperContact raw;
      raw.panel = c.panel;
      raw.pressed = c.pressed;
      raw.time_ms = c.time_ms;
      cranium::PostOptions o;
      o.index.set_time(c.time_ms);
      physical->post(std::move(raw), std::move(o));
    }
  }

  Pose2 believed_pose() const {
    if (const std::optional<ItemView> b = newest(*physical, type_of<BodyState>())) return (*b)->as<BodyState>().pose;
    return {};
  }

  std::shared_ptr<const MapPercept> latest_map() const {
    const std::optional<ItemView> m = newest(*mission, type_of<MapPercept>());
    if (!m) return nullptr;
    return std::shared_ptr<const MapPercept>((*m)->payload, &(*m)->as<MapPercept>());
  }

  // The core layer: the cognitive model reads what reached it and modulates the workspaces.
  void core_step(TimeMs now) {
    CoreInput in;
    in.now_ms = now;
    in.pose = believed_pose();
    in.explicit_content = mission_winners;
    for (const ItemView& v : mission_winners) {
      if (v->signal == cranium::Signal::mismatch || v->signal == cranium::Signal::novelty) in.signals.push_back(v);
    }
    if (const std::optional<ItemView> b = newest(*mission, type_of<MissionBehavior>())) in.behaviors.push_back(*b);
    if (const std::optional<ItemView> b = newest(*physical, type_of<SimpleBehavior>())) {
      in.behaviors.push_back(in_odometry_frame(*b));  // the core layer's frame, as all of CoreInput
    }
    for (const ItemView& v : by_age(*mission, type_of<MissionStatus>())) {
      if (v->id > last_goal_report) in.goal_reports.push_back(v);
    }
    if (!in.goal_reports.empty()) last_goal_report = in.goal_reports.back()->id;
    in.map = latest_map();

    const CoreCommands out = model->step(in);
    ++counts.core_cycles;
    if (out.attention) {
      mission->command(context_command(*out.attention, out.attention->target));
      physical->command(context_command(*out.attention, in.pose.to_robot(out.attention->target)));
      attention = out.attention;
      ++counts.context_commands;
    }
    if (out.physical) {
      physical->command(*out.physical);
      ++counts.parameter_commands;
    }
    if (out.mission) {
      mission->command(*out.mission);
      ++counts.parameter_commands;
    }
    trace_core(now, out);
  }

  void trace_core(TimeMs now, const CoreCommands& out) {
    if (!trace) return;
    const bool state_due = now >= next_state_trace_ms;
    if (!out.attention && !out.physical && !out.mission && !state_due) return;
    if (state_due) next_state_trace_ms = now + 1000;
    cranium::JsonWriter w;
    w.begin_object().field("t", now).field("ws", "core").field("ev", out.attention ? "attention" : "core_state");
    if (out.attention) {
      w.key("target").begin_array().value(out.attention->target.x()).value(out.attention->target.y()).end_array();
      w.field("reason", out.attention->reason);
    }
    if (out.physical) w.field("physical_params", true);
    if (out.mission) w.field("mission_params", true);
    w.key("winners").begin_array();
    for (const ItemView& v : mission_winners) w.value(v->id);
    w.end_array();
    w.key("state").begin_object();
    for (const auto& [name, value] : model->state()) w.field(name, value);
    w.end_object().end_object();
    trace->write_line(w.str());
  }

  void send_motor_command() {
    std::optional<MotorCommand> cmd;
    {
      std::lock_guard lock(motor_mutex);
      cmd.swap(pending_motor);
    }
    if (!cmd) return;
    services.motor.command(*cmd);
    ++counts.motor_commands;
  }

  SensoryMotorServices services;
  CeraConfig config;
  std::unique_ptr<CognitiveModel> model;
  cranium::TraceSink* trace;
  cranium::AgentClock clock;
  std::unique_ptr<cranium::Executor> executor;
  mutable std::mutex motor_mutex;
  std::optional<MotorCommand> pending_motor;
  cranium::ItemId running_behavior = 0;  // guarded by motor_mutex
  std::atomic<std::uint64_t> evasive_behaviors{0};
  std::atomic<std::uint64_t> mismatch_percepts{0};
  std::atomic<std::uint64_t> novelty_percepts{0};
  std::atomic<std::uint64_t> stale_actions{0};
  std::unique_ptr<cranium::Workspace> physical;
  std::unique_ptr<cranium::Workspace> mission;

  std::uint64_t last_scan = 0;
  TimeMs next_core_ms = 0;
  TimeMs next_state_trace_ms = 0;
  cranium::ItemId last_goal_report = 0;
  std::vector<ItemView> mission_winners;
  std::optional<Attention> attention;
  AgentCounts counts;
};

CeraAgent::CeraAgent(SensoryMotorServices services, CeraConfig config, std::unique_ptr<CognitiveModel> model,
                     cranium::TraceSink* trace)
    : impl_(std::make_unique<Impl>(services, std::move(config), std::move(model), trace)) {}

CeraAgent::~CeraAgent() = default;

void CeraAgent::cycle(TimeMs now_ms) {
  Impl& a = *impl_;
  a.clock.advance_to(now_ms);
  a.post_sensory_data();
  a.physical->run_cycle();
  a.mission_winners = a.mission->run_cycle().winners;
  if (now_ms >= a.next_core_ms) {
    a.core_step(now_ms);
    a.next_core_ms = now_ms + a.config.core.period_ms;
  }
  a.send_motor_command();
}

AgentSnapshot CeraAgent::snapshot() const {
  const Impl& a = *impl_;
  AgentSnapshot s;
  s.time_ms = a.clock.now();
  s.pose = a.believed_pose();
  if (const std::shared_ptr<const MapPercept> map = a.latest_map()) s.map = map->grid;
  s.attention = a.attention;
  for (const ItemView& v : a.mission->items(type_of<NoveltyPercept>())) s.novelty_targets.push_back(v->as<NoveltyPercept>().target);
  if (const std::optional<ItemView> b = newest(*a.mission, type_of<MissionBehavior>())) s.behavior_target = (*b)->as<MissionBehavior>().target;
  cranium::ItemId running = 0;
  {
    std::lock_guard lock(a.motor_mutex);
    running = a.running_behavior;
  }
  if (const std::optional<ItemView> b = a.physical->find(running)) {
    const SimpleBehavior& sb = (*b)->as<SimpleBehavior>();
    s.current_behavior = std::string(to_string(sb.kind)) + " (" + std::string(to_string(sb.priority)) + ")";
  }
  for (const ItemView& v : a.mission_winners) s.winners.emplace_back(v->type->name);
  s.model_state = a.model->state();
  return s;
}

AgentCounts CeraAgent::counts() const {
  const Impl& a = *impl_;
  AgentCounts c = a.counts;
  c.physical = a.physical->stats();
  c.mission = a.mission->stats();
  c.evasive_behaviors = a.evasive_behaviors;
  c.mismatch_percepts = a.mismatch_percepts;
  c.novelty_percepts = a.novelty_percepts;
  c.stale_actions = a.stale_actions;
  return c;
}

cranium::Workspace& CeraAgent::physical_workspace() { return *impl_->physical; }
cranium::Workspace& CeraAgent::mission_workspace() { return *impl_->mission; }

}  // namespace cera

#include "robots/physics_loop.hpp"

#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <exception>
#include <map>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "robots/errors.hpp"
#include "sensor_exchange.hpp"
#include "services.hpp"

namespace robots {
namespace {

using Clock = std::chrono::steady_clock;

std::vector<cera::BumperPanel> copy_panels(const Simulation& sim) {
  return {sim.bumper_panels().begin(), sim.bumper_panels().end()};
}

std::vector<cera::SonarTransducer> copy_transducers(const Simulation& sim) {
  return {sim.sonar_transducers().begin(), sim.sonar_transducers().end()};
}

void require_valid(const LoopConfig& config) {
  if (config.steps_per_cycle < 1) throw std::invalid_argument("LoopConfig.steps_per_cycle must be >= 1");
  if (!(config.duration_s >= 0.0) || !std::isfinite(config.duration_s)) {
    throw std::invalid_argument("LoopConfig.duration_s must be finite and >= 0");
  }
  if (!(config.realtime_factor > 0.0)) throw std::invalid_argument("LoopConfig.realtime_factor must be > 0");
}

}  // namespace

const char* to_string(LoopStatus status) {
  switch (status) {
    case LoopStatus::completed: return "completed";
    case LoopStatus::diverged: return "diverged";
    case LoopStatus::stopped: return "stopped";
    case LoopStatus::error: return "error";
  }
  return "unknown";
}

struct PhysicsLoop::Impl {
  Impl(Simulation& s, LoopConfig c)
      : sim(s),
        config(c),
        sonar(exchange, copy_transducers(s)),
        bumper(exchange, copy_panels(s)),
        odometry(exchange),
        motor(exchange, s.robot_config().motor) {}

  Simulation& sim;
  LoopConfig config;
  detail::SensorExchange exchange;
  detail::SonarView sonar;
  detail::BumperView bumper;
  detail::OdometryView odometry;
  detail::MotorView motor;

  std::mutex events_mutex;
  std::multimap<TimeMs, std::function<void(Simulation&)>> events;  // equal times keep their order
  std::function<void(const StepView&)> observer;
  std::atomic<bool> stop{false};
  bool ran = false;

  // lockstep: the caller's CERA cycle, run in line between the steps (one thread does both)
  const std::function<void(TimeMs)>* inline_cycle = nullptr;
  std::uint64_t inline_cycles = 0;
  std::exception_ptr cera_error;

  // fast and realtime: the frame handshake between the physics thread and the caller's
  std::mutex cycle_mutex;
  std::condition_variable cycle_changed;
  std::uint64_t cycle_ready = 0;   // id of the newest frame offered to CERA
  TimeMs cycle_time = 0;
  bool physics_finished = false;

  LoopResult result;               // written by the physics side, read after it ended

  void run_due_events(TimeMs now) {
    while (true) {
      std::function<void(Simulation&)> event;
      {
        std::lock_guard lock(events_mutex);
        if (events.empty() || events.begin()->first > now) return;
        event = std::move(events.begin()->second);
        events.erase(events.begin());
      }
      try {
        event(sim);
      } catch (const std::exception& e) {
        throw std::runtime_error(std::string("a scheduled event threw: ") + e.what());
      }
    }
  }

  // Offers the frame of `now` to CERA. Lockstep runs CERA's cycle here, on this thread: the
  // physics would only wait for it, and a hand-over to another thread costs two futex wake-ups
  // and two context switches per cycle. Returns false if the cycle threw (lockstep).
  bool offer_cycle(TimeMs now) {
    if (inline_cycle) {
      try {
        (*inline_cycle)(now);
      } catch (...) {
        cera_error = std::current_exception();
        return false;
      }
      ++inline_cycles;
      return true;
    }
    std::lock_guard lock(cycle_mutex);
    ++cycle_ready;
    cycle_time = now;
    cycle_changed.notify_all();
    return true;
  }

  void apply_command(std::uint64_t& seen, std::optional<ReflexLatency>& reflex) {
    cera::MotorCommand command;
    if (!exchange.take_command(seen, command)) return;
    sim.set_motor_command(command);
    if (command.stimulus_ms >= 0) {
      reflex = ReflexLatency{command.stimulus_ms, command.issued_ms, sim.time_ms()};
      result.reflexes.push_back(*reflex);
    }
  }

  void observe(const std::optional<ReflexLatency>& reflex) {
    if (!observer) return;
    const mjData* d = sim.data();
    const StepView view{sim.time_ms(),
                        sim.step_count(),
                        sim.ground_truth_pose(),
                        sim.odometry(),
                        sim.bumper_pressed(),
                        sim.wheel_command(),
                        sim.motor_command(),
                        reflex,
                        std::span<const double>(d->qpos, static_cast<std::size_t>(sim.model()->nq)),
                        sim.sonar_scan(),
                        sim.sonar_cones(),
                        sim.sonar_scanned()};
    try {
      observer(view);
    } catch (const std::exception& e) {
      throw std::runtime_error(std::string("the step observer threw: ") + e.what());
    }
  }

  void end(LoopStatus status, std::string message) {
    result.status = status;
    result.message = std::move(message);
  }

  // The physics side of the loop: on its own thread (fast, realtime) or the caller's (lockstep).
  void simulate() {
    const TimeMs end_ms = static_cast<TimeMs>(std::llround(config.duration_s * 1000.0));
    const auto wall_start = Clock::now();
    const TimeMs sim_start = sim.time_ms();
    std::uint64_t command_seen = 0;
    try {
      while (true) {
        if (stop.load(std::memory_order_relaxed)) {
          end(LoopStatus::stopped, "stop requested");
          break;
        }
        const TimeMs now = sim.time_ms();
        if (now >= end_ms) {
          end(LoopStatus::completed, "ran for " + std::to_string(config.duration_s) + " s");
          break;
        }
        run_due_events(now);
        sim.sense();
        if (sim.health() != SimulationHealth::running) {
          end(LoopStatus::diverged, sim.health_message());
          break;
        }
        exchange.publish(sim.sonar_scanned() ? &sim.sonar_scan() : nullptr, sim.bumper_pressed(),
                         sim.take_bumper_events(), sim.odometry());
        if (sim.step_count() % static_cast<std::uint64_t>(config.steps_per_cycle) == 0 && !offer_cycle(now)) {
          end(LoopStatus::stopped, "the CERA cycle threw");
          break;
        }
        std::optional<ReflexLatency> reflex;
        apply_command(command_seen, reflex);
        sim.advance();
        if (sim.health() != SimulationHealth::running) {
          end(LoopStatus::diverged, sim.health_message());
          break;
        }
        observe(reflex);
        if (config.mode == LoopMode::realtime) {
          const double sim_seconds = static_cast<double>(sim.time_ms() - sim_start) / 1000.0;
          std::this_thread::sleep_until(
              wall_start + std::chrono::duration_cast<Clock::duration>(
                               std::chrono::duration<double>(sim_seconds / config.realtime_factor)));
        }
      }
    } catch (const std::exception& e) {
      end(LoopStatus::error, e.what());
    }
    result.end_ms = sim.time_ms();
    result.steps = sim.step_count();
    result.warnings = sim.warnings();
    std::lock_guard lock(cycle_mutex);
    physics_finished = true;
    cycle_changed.notify_all();
  }
};

PhysicsLoop::PhysicsLoop(Simulation& simulation, LoopConfig config) {
  require_valid(config);
  impl_ = std::make_unique<Impl>(simulation, config);
}

PhysicsLoop::~PhysicsLoop() = default;

cera::SensoryMotorServices PhysicsLoop::services() {
  return cera::SensoryMotorServices{impl_->sonar, impl_->bumper, impl_->odometry, impl_->motor};
}

void PhysicsLoop::schedule(TimeMs at_ms, std::function<void(Simulation&)> event) {
  if (!event) throw std::invalid_argument("PhysicsLoop::schedule: empty event");
  std::lock_guard lock(impl_->events_mutex);
  impl_->events.emplace(at_ms, std::move(event));
}

void PhysicsLoop::set_step_observer(std::function<void(const StepView&)> observer) {
  impl_->observer = std::move(observer);
}

void PhysicsLoop::request_stop() noexcept { impl_->stop.store(true, std::memory_order_relaxed); }

LoopResult PhysicsLoop::run(const std::function<void(TimeMs now)>& cera_cycle) {
  Impl& s = *impl_;
  if (s.ran) throw std::logic_error("PhysicsLoop::run: a loop runs once");
  s.ran = true;
  if (!cera_cycle) throw std::invalid_argument("PhysicsLoop::run: empty CERA cycle");

  const auto wall_start = Clock::now();
  std::uint64_t cycles = 0;
  if (s.config.mode == LoopMode::lockstep) {
    s.inline_cycle = &cera_cycle;
    s.simulate();
    if (s.cera_error) std::rethrow_exception(s.cera_error);
    cycles = s.inline_cycles;
  } else {
    std::thread physics([&s] { s.simulate(); });
    std::exception_ptr cera_error;
    std::uint64_t seen = 0;
    while (true) {
      std::uint64_t id = 0;
      TimeMs now = 0;
      {
        std::unique_lock lock(s.cycle_mutex);
        s.cycle_changed.wait(lock, [&] { return s.physics_finished || s.cycle_ready > seen; });
        if (s.physics_finished) break;
        id = s.cycle_ready;
        now = s.cycle_time;
      }
      seen = id;
      try {
        cera_cycle(now);
      } catch (...) {
        cera_error = std::current_exception();
        s.stop.store(true, std::memory_order_relaxed);
        break;
      }
      ++cycles;
    }
    physics.join();
    if (cera_error) std::rethrow_exception(cera_error);
  }

  LoopResult result = std::move(s.result);
  result.cycles = cycles;
  result.wall_seconds = std::chrono::duration<double>(Clock::now() - wall_start).count();
  return result;
}

}  // namespace robots

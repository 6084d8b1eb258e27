#pragma once
// A workspace's scheduling policy (workspace.hpp, "Scheduling") as a type. The workspace
// (WorkspaceCore) keeps what every policy shares: its items and their activations, commands,
// the competition and links, and each processor's pending input. A Scheduler owns its own
// queues and state and decides when posts and commands take effect and where and when
// processors run:
//  - rounds (rounds_scheduler.cpp): an inbox applied at the start of run_cycle(), then
//    rounds of every ready processor, committed in a fixed order;
//  - free running (free_running_scheduler.cpp): everything at once, processors drained by
//    tasks on the executor.
// Methods named *_locked are called with the workspace's lock held.
#include <cstdint>
#include <exception>
#include <memory>
#include <mutex>

#include "cranium/clock.hpp"
#include "cranium/context_index.hpp"
#include "cranium/executor.hpp"
#include "cranium/workspace.hpp"

namespace cranium::detail {

class WorkspaceCore;
class ProcessorSlot;
struct Submission;
struct Effects;

class Scheduler : public TaskOwner {
 public:
  virtual ~Scheduler() = default;

  // A post from outside or over a link (its item built), and commands (checked already).
  virtual void submit(Submission s) = 0;
  virtual void command(const ContextCommand& command) = 0;
  virtual void command(const ParameterCommand& command) = 0;

  // On the thread running processor p: it has just posted (its outbox grew) / it is about to
  // read the workspace.
  virtual void posted(ProcessorSlot& p) = 0;
  virtual void reading(ProcessorSlot& p) = 0;

  // An idle processor's pending input has reached processor_threshold: queue it (at this
  // activation).
  virtual void queue_locked(ProcessorSlot& p, double activation, Effects& fx) = 0;
  // A queued processor got new input at `activation` / after a command, its pending
  // activation is now `activation`.
  virtual void input_locked(ProcessorSlot& p, double activation, Effects& fx) = 0;
  virtual void requeue_locked(ProcessorSlot& p, double activation, Effects& fx) = 0;

  // run_cycle(): what comes before the cycle's expiry (rounds: the inbox), then what runs
  // before the competition (rounds: the rounds, whose number it returns; the lock may be
  // released meanwhile; the first processor error is left in `error`).
  virtual void begin_cycle_locked(TimeMs now, Effects& fx) = 0;
  virtual int run_cycle_locked(std::unique_lock<std::mutex>& lock, Effects& fx, std::exception_ptr& error) = 0;

  // Until no processor is queued or running and no input is pending above threshold (free
  // running); at once (rounds, where nothing runs outside run_cycle()).
  virtual void wait_idle() = 0;
  // The workspace is closing (nothing new is queued): waits until none of its tasks is queued
  // or running on the executor.
  virtual void stop_locked(std::unique_lock<std::mutex>& lock) = 0;
};

std::unique_ptr<Scheduler> make_rounds_scheduler(WorkspaceCore& ws);
std::unique_ptr<Scheduler> make_free_running_scheduler(WorkspaceCore& ws);

}  // namespace cranium::detail

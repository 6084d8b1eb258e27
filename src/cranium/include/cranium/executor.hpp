#pragma once
// Executors run the workspaces' processor invocations. The same processors run on either:
//  - SequentialExecutor: the caller's thread, in a fixed order. With the workspace's clock
//    driven by the caller (virtual time) the same inputs give the same trace, always.
//  - ThreadPoolExecutor: N worker threads, highest activation first. A batch (rounds) runs on
//    N threads at most, the caller's among them, so N is the number of cores it uses in
//    either scheduling: with N = 1 a batch runs on the caller alone.
// One executor can serve several workspaces (e.g. the physical and mission workspaces).
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>

namespace cranium {

namespace detail {
// Implemented by Workspace: runs one of its tasks (in rounds, the invocation of one processor
// slot; in free running, a drain that runs the workspace's queued processors).
class TaskOwner {
 public:
  virtual void run_task(std::uint32_t slot) = 0;

 protected:
  ~TaskOwner() = default;
};
}  // namespace detail

struct Task {
  detail::TaskOwner* owner = nullptr;
  std::uint32_t slot = 0;
  double priority = 0.0;  // the processor's activation when it was scheduled
};

class Executor {
 public:
  virtual ~Executor() = default;
  virtual std::size_t worker_count() const = 0;

  // Rounds scheduling: runs every task and returns when all are done. Tasks may run in any
  // order and in parallel; the workspace commits their output in a fixed order afterwards.
  virtual void run_batch(std::span<const Task> tasks) = 0;

  // Free-running scheduling: queue one task; workers take the highest priority first.
  // Returns false when the executor cannot run tasks on its own (SequentialExecutor).
  virtual bool submit(const Task& task) = 0;
  // Whether submitted tasks wait for a worker: a long-running task makes way only then.
  virtual bool has_waiting_tasks() const { return false; }
};

class SequentialExecutor final : public Executor {
 public:
  std::size_t worker_count() const override { return 1; }
  void run_batch(std::span<const Task> tasks) override;
  bool submit(const Task&) override { return false; }
};

class ThreadPoolExecutor final : public Executor {
 public:
  explicit ThreadPoolExecutor(std::size_t workers);  // workers >= 1, else std::invalid_argument
  ~ThreadPoolExecutor() override;                    // finishes queued tasks, then joins
  std::size_t worker_count() const override;
  void run_batch(std::span<const Task> tasks) override;
  bool submit(const Task& task) override;
  bool has_waiting_tasks() const override;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace cranium

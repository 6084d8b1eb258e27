// Executors (src/cranium/src/executor.cpp). Uses threads: LABELS threaded.
#include <cranium/executor.hpp>
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <functional>
#include <future>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>
#include <vector>

#include "test_support.hpp"

namespace cranium {
namespace {

using testing::Gate;

using namespace std::chrono_literals;

// Runs body(slot) for each task and counts the runs per slot.
class Owner final : public detail::TaskOwner {
 public:
  explicit Owner(std::size_t slots, std::function<void(std::uint32_t)> body = {})
      : runs_(slots), body_(std::move(body)) {}
  void run_task(std::uint32_t slot) override {
    ++runs_[slot];
    if (body_) body_(slot);
  }
  int runs(std::uint32_t slot) const { return runs_[slot].load(); }

 private:
  std::vector<std::atomic<int>> runs_;
  std::function<void(std::uint32_t)> body_;
};

std::vector<Task> tasks_for(Owner& owner, std::uint32_t n) {
  std::vector<Task> tasks;
  for (std::uint32_t i = 0; i < n; ++i) tasks.push_back(Task{&owner, i, 0.0});
  return tasks;
}

TEST(SequentialExecutor, RunsABatchInOrderOnTheCallersThread) {
  std::vector<std::uint32_t> order;
  std::set<std::thread::id> threads;
  Owner owner(5, [&](std::uint32_t slot) {
    order.push_back(slot);
    threads.insert(std::this_thread::get_id());
  });
  SequentialExecutor executor;
  std::vector<Task> tasks = tasks_for(owner, 5);
  std::swap(tasks[0], tasks[4]);
  executor.run_batch(tasks);
  EXPECT_EQ(order, (std::vector<std::uint32_t>{4, 1, 2, 3, 0}));
  EXPECT_EQ(threads, (std::set<std::thread::id>{std::this_thread::get_id()}));
}

TEST(SequentialExecutor, CannotRunTasksByItself) {
  Owner owner(1);
  SequentialExecutor executor;
  EXPECT_FALSE(executor.submit(Task{&owner, 0, 1.0}));
  EXPECT_EQ(owner.runs(0), 0);
  EXPECT_EQ(executor.worker_count(), 1u);
}

TEST(SequentialExecutor, RunsEveryTaskAndRethrowsTheFirstError) {
  Owner owner(4, [](std::uint32_t slot) {
    if (slot == 1) throw std::runtime_error("first");
    if (slot == 2) throw std::logic_error("second");
  });
  SequentialExecutor executor;
  EXPECT_THROW(executor.run_batch(tasks_for(owner, 4)), std::runtime_error);
  for (std::uint32_t i = 0; i < 4; ++i) EXPECT_EQ(owner.runs(i), 1);
}

TEST(ThreadPoolExecutor, NeedsAtLeastOneWorker) {
  EXPECT_THROW(ThreadPoolExecutor(0), std::invalid_argument);
  ThreadPoolExecutor pool(3);
  EXPECT_EQ(pool.worker_count(), 3u);
}

TEST(ThreadPoolExecutor, RunsEveryBatchTaskExactlyOnce) {
  Owner owner(2000);
  ThreadPoolExecutor pool(4);
  for (int repeat = 0; repeat < 3; ++repeat) pool.run_batch(tasks_for(owner, 2000));
  for (std::uint32_t i = 0; i < 2000; ++i) ASSERT_EQ(owner.runs(i), 3) << i;
  pool.run_batch({});  // an empty batch returns at once
}

TEST(ThreadPoolExecutor, RunsBatchTasksInParallelWithTheCaller) {
  // three tasks that each wait for the other two: only three threads at once finish them, the
  // caller and two of the pool's three workers (a batch runs on worker_count() threads)
  std::mutex mutex;
  std::condition_variable all_here;
  int arrived = 0;
  std::atomic<int> timed_out{0};
  std::set<std::thread::id> threads;
  Owner owner(3, [&](std::uint32_t) {
    std::unique_lock lock(mutex);
    threads.insert(std::this_thread::get_id());
    ++arrived;
    all_here.notify_all();
    if (!all_here.wait_for(lock, 10s, [&] { return arrived == 3; })) ++timed_out;
  });
  ThreadPoolExecutor pool(3);
  pool.run_batch(tasks_for(owner, 3));
  EXPECT_EQ(timed_out.load(), 0);
  EXPECT_EQ(threads.size(), 3u);
  EXPECT_TRUE(threads.contains(std::this_thread::get_id()));
}

TEST(ThreadPoolExecutor, ABatchRunsOnAtMostWorkerCountThreadsTheCallerFirst) {
  // tasks that wait a while, so that every thread that could join does
  for (const std::size_t workers : {1u, 2u}) {
    std::mutex mutex;
    std::set<std::thread::id> threads;
    Owner owner(40, [&](std::uint32_t) {
      {
        std::lock_guard lock(mutex);
        threads.insert(std::this_thread::get_id());
      }
      std::this_thread::sleep_for(1ms);
    });
    ThreadPoolExecutor pool(workers);
    pool.run_batch(tasks_for(owner, 40));
    for (std::uint32_t i = 0; i < 40; ++i) EXPECT_EQ(owner.runs(i), 1) << i;
    EXPECT_EQ(threads.size(), workers) << workers << " workers";
    EXPECT_TRUE(threads.contains(std::this_thread::get_id()));
  }
}

TEST(ThreadPoolExecutor, TellsWhetherSubmittedTasksWait) {
  Gate gate;
  Owner owner(2, [&](std::uint32_t slot) {
    if (slot == 0) gate.wait();
  });
  ThreadPoolExecutor pool(1);
  EXPECT_FALSE(pool.has_waiting_tasks());
  pool.submit(Task{&owner, 0, 1.0});
  gate.wait_until_entered();  // taken by the only worker: nothing waits
  EXPECT_FALSE(pool.has_waiting_tasks());
  pool.submit(Task{&owner, 1, 1.0});
  EXPECT_TRUE(pool.has_waiting_tasks());
  gate.open();
  while (owner.runs(1) == 0) std::this_thread::yield();
  EXPECT_FALSE(pool.has_waiting_tasks());
  EXPECT_FALSE(SequentialExecutor().has_waiting_tasks());
}

TEST(ThreadPoolExecutor, RunBatchRethrowsAfterEveryTaskHasRun) {
  Owner owner(50, [](std::uint32_t slot) {
    if (slot % 10 == 3) throw std::runtime_error("task failed");
  });
  ThreadPoolExecutor pool(2);
  EXPECT_THROW(pool.run_batch(tasks_for(owner, 50)), std::runtime_error);
  for (std::uint32_t i = 0; i < 50; ++i) EXPECT_EQ(owner.runs(i), 1) << i;
}

TEST(ThreadPoolExecutor, SubmittedTasksRunHighestPriorityFirst) {
  Gate gate;
  std::mutex mutex;
  std::vector<std::uint32_t> order;
  Owner owner(6, [&](std::uint32_t slot) {
    if (slot == 0) {
      gate.wait();
      return;
    }
    std::lock_guard lock(mutex);
    order.push_back(slot);
  });
  {
    ThreadPoolExecutor pool(1);
    ASSERT_TRUE(pool.submit(Task{&owner, 0, 100.0}));
    gate.wait_until_entered();  // the only worker is busy: the rest queue up
    pool.submit(Task{&owner, 1, 0.1});
    pool.submit(Task{&owner, 2, 0.9});
    pool.submit(Task{&owner, 3, 0.5});
    pool.submit(Task{&owner, 4, 0.9});  // ties: first in, first out
    pool.submit(Task{&owner, 5, 0.7});
    gate.open();
  }  // the destructor finishes the queue
  EXPECT_EQ(order, (std::vector<std::uint32_t>{2, 4, 5, 3, 1}));
}

TEST(ThreadPoolExecutor, DestructorFinishesQueuedTasks) {
  Gate gate;
  Owner owner(101, [&](std::uint32_t slot) {
    if (slot == 0) gate.wait();
  });
  {
    ThreadPoolExecutor pool(1);
    pool.submit(Task{&owner, 0, 1.0});
    gate.wait_until_entered();
    for (std::uint32_t i = 1; i <= 100; ++i) pool.submit(Task{&owner, i, 0.5});
    gate.open();
  }
  for (std::uint32_t i = 0; i <= 100; ++i) EXPECT_EQ(owner.runs(i), 1) << i;
}

TEST(ThreadPoolExecutor, ABatchFinishesWhileEveryWorkerIsBusy) {
  Gate gate;
  Owner blocker(1, [&](std::uint32_t) { gate.wait(); });
  Owner work(20);
  ThreadPoolExecutor pool(1);
  pool.submit(Task{&blocker, 0, 1.0});
  gate.wait_until_entered();
  pool.run_batch(tasks_for(work, 20));  // the caller runs them all
  for (std::uint32_t i = 0; i < 20; ++i) EXPECT_EQ(work.runs(i), 1);
  gate.open();
}

TEST(ThreadPoolExecutor, ATaskMayRunABatchOnTheSamePool) {
  ThreadPoolExecutor pool(2);
  Owner inner(10);
  std::promise<void> done;
  Owner outer(1, [&](std::uint32_t) {
    pool.run_batch(tasks_for(inner, 10));
    done.set_value();
  });
  pool.submit(Task{&outer, 0, 1.0});
  ASSERT_EQ(done.get_future().wait_for(30s), std::future_status::ready);
  for (std::uint32_t i = 0; i < 10; ++i) EXPECT_EQ(inner.runs(i), 1);
}

}  // namespace
}  // namespace cranium

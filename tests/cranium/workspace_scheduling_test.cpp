// Scheduling on thread pools: rounds determinism across worker counts, free running
// (src/cranium/src/workspace_scheduling.cpp). Uses threads: LABELS threaded.
#include <cranium/cranium.hpp>
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <optional>
#include <set>
#include <stdexcept>
#include <thread>

#include "test_support.hpp"

namespace cranium {
namespace {

using namespace cranium::testing;
using namespace std::chrono_literals;

struct Raw : Payload {
  static constexpr std::string_view kTypeName = "raw";
  double x = 0, y = 0;
  int seq = 0;
  Raw(double x_, double y_, int s) : x(x_), y(y_), seq(s) {}
  void describe(JsonWriter& out) const override {
    out.field("x", x);
    out.field("y", y);
    out.field("seq", seq);
  }
};

// --- rounds: the same input gives the same trace on any executor ------------------------

// Two linked workspaces with many processors per round, capacity pressure, expiry and
// commands, driven for 40 cycles. Returns the whole trace.
std::string run_rounds_scenario(Executor& executor, std::uint64_t seed = 2009) {
  AgentClock clock;
  MemoryTraceSink sink;
  WorkspaceParams physical_params;
  physical_params.capacity = 60;
  physical_params.item_ttl_ms = 800;
  physical_params.item_threshold = 0.2;
  physical_params.processor_threshold = 0.3;

  WorkspaceBuilder pb("physical", clock, executor);
  pb.set_id(1).set_params(physical_params).set_trace(&sink).accept_external<Raw>("sonar");
  for (int i = 0; i < 6; ++i) {
    pb.add(processor("pre_" + std::to_string(i),
                     {.inputs = {type_of<Raw>()}, .outputs = {type_of<Ping>()}},
                     [i](ProcessorContext& ctx, std::span<const ItemView> in) {
                       for (const ItemView& v : in) {
                         const Raw& r = v->as<Raw>();
                         PostOptions o = located(r.x + 0.1 * i, r.y);
                         o.provenance = {v->id};
                         if (r.seq % 5 == i % 5) o.salience = 0.9;
                         ctx.post(Ping(1000 * i + r.seq), o);
                       }
                     }));
  }
  pb.add(processor("aggregator",
                   {.inputs = {type_of<Ping>()},
                    .queries = {type_of<Composite>()},
                    .outputs = {type_of<Composite>()}},
                   [](ProcessorContext& ctx, std::span<const ItemView> in) {
                     PostOptions o;
                     o.index = in[0]->index;
                     int sum = static_cast<int>(ctx.items<Composite>().size());
                     for (std::size_t k = 0; k < in.size() && k < 4; ++k) {
                       o.provenance.push_back(in[k]->id);
                       sum += in[k]->as<Ping>().n;
                     }
                     ctx.post(Composite(sum), o);
                   }));
  pb.add(processor("predictor", {.inputs = {type_of<Ping>()}, .outputs = {type_of<Mismatch>()}},
                   [](ProcessorContext& ctx, std::span<const ItemView> in) {
                     for (const ItemView& v : in) {
                       if (v->as<Ping>().n % 7 == 0) ctx.post(Mismatch(), PostOptions{.index = v->index});
                     }
                   }));
  pb.add(processor("reflex",
                   {.inputs = {type_of<Composite>(), type_of<Mismatch>()}, .outputs = {type_of<Pong>()}},
                   [](ProcessorContext& ctx, std::span<const ItemView> in) {
                     ctx.post(Pong(static_cast<int>(in.size())), PostOptions{.index = in[0]->index});
                   }));
  auto physical = pb.build();

  WorkspaceBuilder mb("mission", clock, executor);
  mb.set_id(2).set_trace(&sink).accept_external<Composite>().accept_external<Ping>();
  mb.add(processor("walls", {.inputs = {type_of<Composite>()}, .outputs = {type_of<Pong>()}},
                   [](ProcessorContext& ctx, std::span<const ItemView> in) {
                     for (const ItemView& v : in) ctx.post(Pong(v->as<Composite>().sum % 100));
                   }));
  mb.add(processor("nearest", {.inputs = {type_of<Ping>()}, .queries = {type_of<Pong>()}, .outputs = {type_of<Pong>()}},
                   [](ProcessorContext& ctx, std::span<const ItemView>) {
                     ctx.post(Pong(static_cast<int>(ctx.items<Pong>().size())));
                   }));
  auto mission = mb.build();
  physical->link(*mission, {type_of<Composite>()}, LinkPolicy::every_item);
  physical->link(*mission, {type_of<Ping>()}, LinkPolicy::winners);

  Random rng(seed);
  Random placement = rng.stream("placement");
  int seq = 0;
  for (int step = 0; step < 40; ++step) {
    clock.advance_by(45);
    const auto posts = placement.below(4);
    for (std::uint64_t k = 0; k < posts; ++k) {
      physical->post(Raw(placement.uniform(-3, 3), placement.uniform(-3, 3), seq++));
    }
    if (step % 6 == 0) physical->command(focus_on(placement.uniform(-3, 3), placement.uniform(-3, 3)));
    if (step % 9 == 4) {
      ParameterCommand c;
      c.winners_per_cycle = 2 + step % 3;
      c.decay_rate_per_s = 0.1 + 0.05 * (step % 4);
      physical->command(c);
    }
    physical->run_cycle();
    mission->run_cycle();
  }
  return sink.joined();
}

TEST(RoundsScheduling, IdenticalInputGivesAByteIdenticalTrace) {
  SequentialExecutor a, b;
  const std::string first = run_rounds_scenario(a);
  const std::string second = run_rounds_scenario(b);
  EXPECT_EQ(first, second);
  EXPECT_NE(first, run_rounds_scenario(a, 2010));  // the trace does depend on the input
  // the scenario exercises what it should
  for (const char* ev : {"post", "dispatch", "evict", "expire", "win", "forward", "context",
                         "activation", "params"}) {
    EXPECT_NE(first.find(std::string(R"("ev":")") + ev + "\""), std::string::npos) << ev;
  }
}

TEST(RoundsScheduling, TheTraceIsTheSameWithOneTwoAndEightPoolWorkers) {
  SequentialExecutor sequential;
  const std::string expected = run_rounds_scenario(sequential);
  std::size_t dispatches = 0;
  for (std::size_t at = expected.find("\"dispatch\""); at != std::string::npos;
       at = expected.find("\"dispatch\"", at + 1)) {
    ++dispatches;
  }
  EXPECT_GT(dispatches, 200u);
  for (const std::size_t workers : {1u, 2u, 8u}) {
    ThreadPoolExecutor pool(workers);
    EXPECT_EQ(run_rounds_scenario(pool), expected) << workers << " workers";
    EXPECT_EQ(run_rounds_scenario(pool), expected) << workers << " workers, again";
  }
}

// A ring of relays that each work for `work` per invocation, 12 tokens in flight, 10 cycles.
// Returns the trace; the threads that ran invocations go into `threads`.
std::string run_working_rounds(Executor& executor, std::chrono::microseconds work,
                               std::set<std::thread::id>& threads) {
  constexpr std::size_t kRelays = 12;
  const DynamicTypes types(kRelays);
  AgentClock clock;
  MemoryTraceSink sink;
  std::mutex mutex;
  WorkspaceBuilder b("physical", clock, executor);
  b.set_trace(&sink);
  for (std::size_t i = 0; i < kRelays; ++i) {
    b.accept_external(types[i]);
    b.add(processor("relay_" + std::to_string(i), {.inputs = {types[i]}, .outputs = {types[(i + 1) % kRelays]}},
                    [&, i](ProcessorContext& ctx, std::span<const ItemView> in) {
                      const auto until = std::chrono::steady_clock::now() + work;
                      while (std::chrono::steady_clock::now() < until) {
                      }
                      {
                        std::lock_guard lock(mutex);
                        threads.insert(std::this_thread::get_id());
                      }
                      for (const ItemView& v : in) {
                        ctx.post(types[(i + 1) % kRelays], std::make_shared<const Ping>(static_cast<const Ping&>(*v->payload).n + 1), {});
                      }
                    }));
  }
  auto ws = b.build();
  for (std::size_t i = 0; i < kRelays; ++i) ws->post(types[i], std::make_shared<const Ping>(static_cast<int>(100 * i)));
  for (int cycle = 0; cycle < 10; ++cycle) {
    clock.advance_by(10);
    ws->run_cycle();
  }
  return sink.joined();
}

TEST(RoundsScheduling, RoundsWorthSharingRunOnEveryWorkerWithTheSameTrace) {
  std::set<std::thread::id> sequential_threads;
  SequentialExecutor sequential;
  const std::string expected = run_working_rounds(sequential, 50us, sequential_threads);
  EXPECT_EQ(sequential_threads.size(), 1u);
  ThreadPoolExecutor pool(2);
  std::set<std::thread::id> threads;
  EXPECT_EQ(run_working_rounds(pool, 50us, threads), expected);
  // 12 invocations of 50 us a round: the caller and a worker share the rounds
  EXPECT_TRUE(threads.contains(std::this_thread::get_id()));
  EXPECT_GE(threads.size(), 2u);
}

TEST(RoundsScheduling, AnErrorPropagatesAfterTheRoundsOtherTasksOnAPool) {
  AgentClock clock;
  ThreadPoolExecutor pool(2);
  std::atomic<int> healthy{0};
  WorkspaceBuilder b("physical", clock, pool);
  b.accept_external<Ping>();
  b.add(processor("faulty", {.inputs = {type_of<Ping>()}},
                  [](ProcessorContext&, auto) { throw std::runtime_error("boom"); }));
  for (int i = 0; i < 8; ++i) {
    b.add(processor("healthy_" + std::to_string(i), {.inputs = {type_of<Ping>()}},
                    [&](ProcessorContext&, auto) {
                      std::this_thread::sleep_for(2ms);
                      ++healthy;
                    }));
  }
  auto ws = b.build();
  ws->post(Ping());
  EXPECT_THROW(ws->run_cycle(), std::runtime_error);
  EXPECT_EQ(healthy.load(), 8);
  EXPECT_EQ(ws->stats().processor_errors, 1u);
}

// --- free running -----------------------------------------------------------------------

TEST(FreeRunning, ThousandProcessorsOnEightWorkersProcessEverythingExactlyOnce) {
  constexpr std::size_t kChains = 10, kLength = 100, kTokens = 20;
  const DynamicTypes types(kChains * kLength);
  AgentClock clock;
  ThreadPoolExecutor pool(8);
  WorkspaceParams params;
  params.capacity = 100000;
  WorkspaceBuilder b("physical", clock, pool);
  b.set_scheduling(Scheduling::free_running).set_params(params);

  struct Tally {
    std::vector<int> seen = std::vector<int>(kTokens, 0);  // per token
    int invocations = 0;
    std::atomic<bool> inside{false};
  };
  std::vector<Tally> tally(kChains * kLength);
  std::atomic<int> overlaps{0};
  for (std::size_t c = 0; c < kChains; ++c) {
    b.accept_external(types[c * kLength], "seed");
    for (std::size_t k = 0; k < kLength; ++k) {
      const std::size_t i = c * kLength + k;
      Ports ports{.inputs = {types[i]}};
      if (k + 1 < kLength) ports.outputs = {types[i + 1]};
      b.add(processor("p" + std::to_string(i), ports,
                      [&, i, k](ProcessorContext& ctx, std::span<const ItemView> in) {
                        Tally& t = tally[i];
                        if (t.inside.exchange(true)) ++overlaps;
                        ++t.invocations;
                        for (const ItemView& v : in) {
                          const int token = static_cast<const Ping&>(*v->payload).n;
                          ++t.seen[static_cast<std::size_t>(token)];
                          if (k + 1 < kLength) {
                            ctx.post(types[i + 1], std::make_shared<const Ping>(token),
                                     PostOptions{.provenance = {v->id}});
                          }
                        }
                        t.inside = false;
                      }));
    }
  }
  auto ws = b.build();
  for (std::size_t token = 0; token < kTokens; ++token) {
    for (std::size_t c = 0; c < kChains; ++c) {
      ws->post(types[c * kLength], std::make_shared<const Ping>(static_cast<int>(token)));
    }
  }
  ws->wait_idle();

  EXPECT_EQ(overlaps.load(), 0);
  int invocations = 0;
  for (std::size_t i = 0; i < tally.size(); ++i) {
    for (std::size_t token = 0; token < kTokens; ++token) {
      ASSERT_EQ(tally[i].seen[token], 1) << "processor p" << i << ", token " << token;
    }
    invocations += tally[i].invocations;
  }
  const WorkspaceStats s = ws->stats();
  EXPECT_EQ(s.delivered, kChains * kLength * kTokens);
  EXPECT_EQ(s.posted, kChains * kLength * kTokens);  // seeds plus one onward post per hop
  EXPECT_EQ(s.invocations, static_cast<std::uint64_t>(invocations));
  EXPECT_EQ(s.processor_errors, 0u);
  EXPECT_EQ(s.below_threshold, 0u);
  EXPECT_EQ(s.evicted, 0u);
  const CycleReport report = ws->run_cycle();
  EXPECT_EQ(report.rounds, 0);
  EXPECT_EQ(report.committed, kChains * kLength * kTokens);
  EXPECT_EQ(report.winners.size(), 3u);
}

TEST(FreeRunning, CommitsAtOnceAndRunsProcessorsWithoutACycle) {
  AgentClock clock;
  ThreadPoolExecutor pool(2);
  auto ws = WorkspaceBuilder("physical", clock, pool)
                .set_scheduling(Scheduling::free_running)
                .accept_external<Ping>()
                .add(echo_pings_as_pongs())
                .build();
  EXPECT_EQ(ws->scheduling(), Scheduling::free_running);
  ws->post(Ping(5));
  EXPECT_EQ(ws->items(type_of<Ping>()).size(), 1u);  // committed by post() itself
  ws->wait_idle();
  ASSERT_EQ(ws->items(type_of<Pong>()).size(), 1u);
  EXPECT_EQ(ws->items(type_of<Pong>())[0]->as<Pong>().n, 5);
  ws->command(focus_on(0, 0));  // applied at once
  EXPECT_TRUE(ws->context());
}

TEST(FreeRunning, ProcessorErrorsAreCountedAndTracedAndTheRestCarriesOn) {
  AgentClock clock;
  ThreadPoolExecutor pool(2);
  MemoryTraceSink sink;
  std::atomic<int> ok{0};
  auto ws = WorkspaceBuilder("physical", clock, pool)
                .set_scheduling(Scheduling::free_running)
                .set_trace(&sink, kTraceError)
                .accept_external<Ping>()
                .add(processor("picky", {.inputs = {type_of<Ping>()}},
                               [&](ProcessorContext&, std::span<const ItemView> in) {
                                 if (in[0]->as<Ping>().n % 2) throw std::runtime_error("odd ping");
                                 ++ok;
                               }))
                .build();
  for (int n = 0; n < 10; ++n) {
    ws->post(Ping(n));
    ws->wait_idle();  // one item per invocation
  }
  EXPECT_EQ(ws->stats().processor_errors, 5u);
  EXPECT_EQ(ok.load(), 5);
  const auto lines = sink.lines();
  ASSERT_EQ(lines.size(), 5u);
  EXPECT_NE(lines[0].find(R"("ev":"error","proc":"picky","what":"odd ping")"), std::string::npos) << lines[0];
  EXPECT_NO_THROW(ws->run_cycle());
}

TEST(FreeRunning, AnUndeclaredPostIsAProcessorErrorNamingProcessorAndType) {
  AgentClock clock;
  ThreadPoolExecutor pool(1);
  MemoryTraceSink sink;
  auto ws = WorkspaceBuilder("physical", clock, pool)
                .set_scheduling(Scheduling::free_running)
                .set_trace(&sink, kTraceError)
                .accept_external<Ping>()
                .add(processor("sneaky", {.inputs = {type_of<Ping>()}},
                               [](ProcessorContext& ctx, auto) { ctx.post(Pong(1)); }))
                .build();
  ws->post(Ping());
  ws->wait_idle();
  EXPECT_EQ(ws->stats().processor_errors, 1u);
  ASSERT_EQ(sink.lines().size(), 1u);
  EXPECT_NE(sink.lines()[0].find("'sneaky'"), std::string::npos) << sink.lines()[0];
  EXPECT_NE(sink.lines()[0].find("'pong'"), std::string::npos) << sink.lines()[0];
}

TEST(FreeRunning, AProcessorReadsItsOwnPostsOfTheSameInvocation) {
  AgentClock clock;
  ThreadPoolExecutor pool(2);
  std::vector<std::size_t> seen;     // items<Pong>().size() after each post
  std::vector<int> newest;           // newest<Pong>() after each post
  auto ws = WorkspaceBuilder("physical", clock, pool)
                .set_scheduling(Scheduling::free_running)
                .accept_external<Ping>()
                .add(processor("writer",
                               {.inputs = {type_of<Ping>()}, .queries = {type_of<Pong>()},
                                .outputs = {type_of<Pong>()}},
                               [&](ProcessorContext& ctx, auto) {
                                 for (int n = 1; n <= 3; ++n) {
                                   ctx.post(Pong(n));
                                   seen.push_back(ctx.items<Pong>().size());
                                   const std::optional<ItemView> v = ctx.newest<Pong>();
                                   newest.push_back(v ? (*v)->as<Pong>().n : -1);
                                 }
                               }))
                .build();
  ws->post(Ping());
  ws->wait_idle();
  EXPECT_EQ(seen, (std::vector<std::size_t>{1, 2, 3}));
  EXPECT_EQ(newest, (std::vector<int>{1, 2, 3}));
  EXPECT_EQ(ws->items(type_of<Pong>()).size(), 3u);
}

TEST(FreeRunning, EveryPostOfALongInvocationIsCommittedInOrderUnderCapacity) {
  AgentClock clock;
  ThreadPoolExecutor pool(2);
  WorkspaceParams p;
  p.capacity = 50;
  constexpr int kPosts = 1000;  // many times the outbox's bound
  std::vector<int> observed;    // observers run on the committing thread, one at a time here
  auto ws = WorkspaceBuilder("physical", clock, pool)
                .set_scheduling(Scheduling::free_running)
                .set_params(p)
                .accept_external<Ping>()
                .add(processor("burst", {.inputs = {type_of<Ping>()}, .outputs = {type_of<Pong>()}},
                               [&](ProcessorContext& ctx, auto) {
                                 for (int n = 0; n < kPosts; ++n) ctx.post(Pong(n));
                               }))
                .build();
  ws->observe(type_of<Pong>(), [&](const ItemView& v) { observed.push_back(v->as<Pong>().n); });
  ws->post(Ping());
  ws->wait_idle();
  std::vector<int> expected(kPosts);
  for (int n = 0; n < kPosts; ++n) expected[static_cast<std::size_t>(n)] = n;
  EXPECT_EQ(observed, expected);
  const WorkspaceStats s = ws->stats();
  EXPECT_EQ(s.posted, kPosts + 1u);
  EXPECT_EQ(s.evicted, kPosts + 1u - 50u);
  EXPECT_EQ(s.live_items, 50u);
  // the ping went first (oldest, equal activation), then the oldest pongs
  const std::vector<ItemView> left = ws->items(type_of<Pong>());
  ASSERT_EQ(left.size(), 50u);
  EXPECT_EQ(left.front()->as<Pong>().n, kPosts - 1);
  EXPECT_EQ(left.back()->as<Pong>().n, kPosts - 50);
}

TEST(FreeRunning, PostsMadeBeforeAProcessorThrowsAreCommitted) {
  AgentClock clock;
  ThreadPoolExecutor pool(2);
  auto ws = WorkspaceBuilder("physical", clock, pool)
                .set_scheduling(Scheduling::free_running)
                .accept_external<Ping>()
                .add(processor("half", {.inputs = {type_of<Ping>()}, .outputs = {type_of<Pong>()}},
                               [](ProcessorContext& ctx, auto) {
                                 ctx.post(Pong(1));
                                 throw std::runtime_error("after one post");
                               }))
                .build();
  ws->post(Ping());
  ws->wait_idle();
  EXPECT_EQ(ws->stats().processor_errors, 1u);
  const std::vector<ItemView> pongs = ws->items(type_of<Pong>());
  ASSERT_EQ(pongs.size(), 1u);
  EXPECT_EQ(pongs[0]->producer, "half");
}

TEST(FreeRunning, ProcessorUnderThresholdRunsAsSoonAsAContextCommandRaisesItsInput) {
  AgentClock clock;
  ThreadPoolExecutor pool(2);
  WorkspaceParams p;
  p.processor_threshold = 0.6;
  std::atomic<int> runs{0};
  auto ws = WorkspaceBuilder("physical", clock, pool)
                .set_scheduling(Scheduling::free_running)
                .set_params(p)
                .accept_external<Ping>()
                .add(processor("reader", {.inputs = {type_of<Ping>()}},
                               [&](ProcessorContext&, auto) { ++runs; }))
                .build();
  ws->post(Ping(), located(3, 0));
  ws->wait_idle();
  EXPECT_EQ(runs.load(), 0);
  EXPECT_DOUBLE_EQ(ws->processor_activation("reader"), 0.5);
  ws->command(focus_on(3, 0));
  ws->wait_idle();
  EXPECT_EQ(runs.load(), 1);
}

TEST(FreeRunning, InputArrivingWhileAProcessorRunsIsHandedOverAfterwards) {
  AgentClock clock;
  ThreadPoolExecutor pool(4);
  Gate gate;
  std::atomic<int> overlaps{0};
  std::atomic<bool> inside{false};
  std::vector<std::size_t> batch_sizes;  // only the processor touches it
  auto ws = WorkspaceBuilder("physical", clock, pool)
                .set_scheduling(Scheduling::free_running)
                .accept_external<Ping>()
                .add(processor("slow", {.inputs = {type_of<Ping>()}},
                               [&](ProcessorContext&, std::span<const ItemView> in) {
                                 if (inside.exchange(true)) ++overlaps;
                                 batch_sizes.push_back(in.size());
                                 if (in[0]->as<Ping>().n == 0) gate.wait();
                                 inside = false;
                               }))
                .build();
  ws->post(Ping(0));
  gate.wait_until_entered();
  for (int n = 1; n <= 5; ++n) ws->post(Ping(n));  // idle workers, but "slow" is busy
  std::this_thread::sleep_for(20ms);
  gate.open();
  ws->wait_idle();
  EXPECT_EQ(overlaps.load(), 0);
  EXPECT_EQ(batch_sizes, (std::vector<std::size_t>{1, 5}));
  EXPECT_EQ(ws->stats().invocations, 2u);
  EXPECT_EQ(ws->stats().delivered, 6u);
}

TEST(FreeRunning, HigherActivationProcessorsRunFirst) {
  AgentClock clock;
  ThreadPoolExecutor pool(1);
  Gate gate;
  auto blocker = WorkspaceBuilder("blocker", clock, pool)
                     .set_scheduling(Scheduling::free_running)
                     .accept_external<Ping>()
                     .add(processor("gate", {.inputs = {type_of<Ping>()}},
                                    [&](ProcessorContext&, auto) { gate.wait(); }))
                     .build();
  const DynamicTypes types(3);
  std::mutex mutex;
  std::vector<std::string> order;
  WorkspaceBuilder b("physical", clock, pool);
  b.set_scheduling(Scheduling::free_running);
  for (std::size_t i = 0; i < 3; ++i) {
    b.accept_external(types[i]);
    b.add(processor("p" + std::to_string(i), {.inputs = {types[i]}},
                    [&, i](ProcessorContext&, auto) {
                      std::lock_guard lock(mutex);
                      order.push_back("p" + std::to_string(i));
                    }));
  }
  auto ws = b.build();
  blocker->post(Ping());
  gate.wait_until_entered();  // the only worker is busy
  ws->post(types[0], std::make_shared<const Ping>(), with_salience(0.1));
  ws->post(types[1], std::make_shared<const Ping>(), with_salience(0.9));
  ws->post(types[2], std::make_shared<const Ping>(), with_salience(0.5));
  gate.open();
  ws->wait_idle();
  blocker->wait_idle();
  EXPECT_EQ(order, (std::vector<std::string>{"p1", "p2", "p0"}));
}

TEST(FreeRunning, NewInputRaisesAQueuedProcessorsPriority) {
  AgentClock clock;
  ThreadPoolExecutor pool(1);
  Gate gate;
  auto blocker = WorkspaceBuilder("blocker", clock, pool)
                     .set_scheduling(Scheduling::free_running)
                     .accept_external<Ping>()
                     .add(processor("gate", {.inputs = {type_of<Ping>()}},
                                    [&](ProcessorContext&, auto) { gate.wait(); }))
                     .build();
  const DynamicTypes types(2);
  std::mutex mutex;
  std::vector<std::string> order;
  WorkspaceBuilder b("physical", clock, pool);
  b.set_scheduling(Scheduling::free_running);
  for (std::size_t i = 0; i < 2; ++i) {
    b.accept_external(types[i]);
    b.add(processor("p" + std::to_string(i), {.inputs = {types[i]}},
                    [&, i](ProcessorContext&, auto) {
                      std::lock_guard lock(mutex);
                      order.push_back("p" + std::to_string(i));
                    }));
  }
  auto ws = b.build();
  blocker->post(Ping());
  gate.wait_until_entered();
  ws->post(types[0], std::make_shared<const Ping>(), with_salience(0.2));  // p0 queued at 0.35
  ws->post(types[1], std::make_shared<const Ping>(), with_salience(0.6));  // p1 queued at 0.55
  ws->post(types[0], std::make_shared<const Ping>(), with_salience(1.0));  // p0 rises to 0.75
  gate.open();
  ws->wait_idle();
  blocker->wait_idle();
  EXPECT_EQ(order, (std::vector<std::string>{"p0", "p1"}));
  EXPECT_EQ(ws->stats().invocations, 2u);
  EXPECT_EQ(ws->stats().delivered, 3u);
}

// Free running uses every worker: two processors that each work for a while run at the same
// time on a pool of two, not one after the other.
TEST(FreeRunning, SlowProcessorsRunOnEveryWorkerAtOnce) {
  AgentClock clock;
  ThreadPoolExecutor pool(2);
  constexpr int kHops = 30;
  std::atomic<int> inside{0};
  std::atomic<int> late_overlaps{0};  // invocations past the first half that met the other loop
  std::atomic<int> last_ping{0}, last_pong{0};
  const auto work = [&](int n) {
    const int others = inside.fetch_add(1);
    std::this_thread::sleep_for(1ms);
    if (n > kHops / 2 && (others > 0 || inside.load() > 1)) ++late_overlaps;
    inside.fetch_sub(1);
  };
  auto ws = WorkspaceBuilder("physical", clock, pool)
                .set_scheduling(Scheduling::free_running)
                .accept_external<Ping>()
                .accept_external<Pong>()
                .add(processor("ping_loop", {.inputs = {type_of<Ping>()}, .outputs = {type_of<Ping>()}},
                               [&](ProcessorContext& ctx, std::span<const ItemView> in) {
                                 const int n = in[0]->as<Ping>().n;
                                 work(n);
                                 last_ping = n;
                                 if (n < kHops) ctx.post(Ping(n + 1));
                               }))
                .add(processor("pong_loop", {.inputs = {type_of<Pong>()}, .outputs = {type_of<Pong>()}},
                               [&](ProcessorContext& ctx, std::span<const ItemView> in) {
                                 const int n = in[0]->as<Pong>().n;
                                 work(n);
                                 last_pong = n;
                                 if (n < kHops) ctx.post(Pong(n + 1));
                               }))
                .build();
  ws->post(Ping(1));
  ws->post(Pong(1));
  ws->wait_idle();
  EXPECT_EQ(last_ping.load(), kHops);
  EXPECT_EQ(last_pong.load(), kHops);
  // one worker (or one drain) would run the two loops one after the other: never an overlap
  EXPECT_GT(late_overlaps.load(), 0);
}

// A loop in one workspace keeps the pool's one worker busy; an item posted to another
// workspace on the same pool is served within a few of the loop's drain batches (a drain makes
// way after 64 invocations when other tasks wait), not when the loop ends. Hops are counted
// from the post's return, when the other's task is on the pool: the test thread itself may be
// descheduled for milliseconds by a busy machine before it posts (with a loop of fixed length,
// that alone ended the loop first, in 70 runs of 100). The loop goes on until the other has run,
// or for kMaxHops, where a scheduler that starves the other would let it run.
TEST(FreeRunning, ABusyWorkspaceDoesNotStarveAnotherOnTheSamePool) {
  AgentClock clock;
  ThreadPoolExecutor pool(1);
  constexpr int kMaxHops = 1000000;
  constexpr int kFairHops = 1000;
  std::atomic<int> hops{0};
  std::atomic<int> hops_when_other_ran{-1};
  auto busy = WorkspaceBuilder("busy", clock, pool)
                  .set_scheduling(Scheduling::free_running)
                  .accept_external<Ping>()
                  .add(processor("loop", {.inputs = {type_of<Ping>()}, .outputs = {type_of<Ping>()}},
                                 [&](ProcessorContext& ctx, std::span<const ItemView> in) {
                                   ++hops;
                                   const int n = in[0]->as<Ping>().n;
                                   if (n < kMaxHops && hops_when_other_ran.load() < 0) ctx.post(Ping(n + 1));
                                 }))
                  .build();
  auto other = WorkspaceBuilder("other", clock, pool)
                   .set_scheduling(Scheduling::free_running)
                   .accept_external<Ping>()
                   .add(processor("once", {.inputs = {type_of<Ping>()}},
                                  [&](ProcessorContext&, auto) { hops_when_other_ran = hops.load(); }))
                   .build();
  busy->post(Ping(1));
  while (hops.load() < 100) std::this_thread::yield();
  other->post(Ping());
  const int hops_after_post = hops.load();
  other->wait_idle();
  busy->wait_idle();
  ASSERT_GE(hops_when_other_ran.load(), 100);  // the loop was running
  EXPECT_LT(hops.load(), kMaxHops);            // it ended because the other ran
  EXPECT_LT(hops_when_other_ran.load() - hops_after_post, kFairHops)
      << "posted at hop " << hops_after_post << ", served at hop " << hops_when_other_ran.load();
}

TEST(FreeRunning, LinksForwardFromWorkerThreads) {
  AgentClock clock;
  ThreadPoolExecutor pool(2);
  auto mission = WorkspaceBuilder("mission", clock, pool)
                     .set_scheduling(Scheduling::free_running)
                     .accept_external<Pong>()
                     .build();
  auto physical = WorkspaceBuilder("physical", clock, pool)
                      .set_scheduling(Scheduling::free_running)
                      .accept_external<Ping>()
                      .add(echo_pings_as_pongs())
                      .build();
  physical->link(*mission, {type_of<Pong>()}, LinkPolicy::every_item);
  std::atomic<int> observed{0};
  mission->observe(type_of<Pong>(), [&](const ItemView& v) {
    EXPECT_EQ(v->producer, "link:physical");
    ++observed;
  });
  for (int n = 0; n < 200; ++n) physical->post(Ping(n));
  physical->wait_idle();  // forwards land before the processor finishes
  mission->wait_idle();
  EXPECT_EQ(mission->items().size(), 200u);
  EXPECT_EQ(physical->stats().forwarded, 200u);
  EXPECT_EQ(observed.load(), 200);  // observers ran on the committing (worker) threads
}

// Ping-pong between two workspaces linked both ways, on two workers, endless until one goes.
struct PingPong {
  AgentClock clock;
  ThreadPoolExecutor pool{2};
  std::unique_ptr<Workspace> mission;
  std::unique_ptr<Workspace> physical;

  static std::unique_ptr<Workspace> echo(const std::string& name, AgentClock& clock, Executor& pool, bool ping_in) {
    WorkspaceBuilder b(name, clock, pool);
    b.set_scheduling(Scheduling::free_running);
    const ItemType in = ping_in ? type_of<Ping>() : type_of<Pong>();
    const ItemType out = ping_in ? type_of<Pong>() : type_of<Ping>();
    if (ping_in) b.accept_external<Ping>();
    else b.accept_external<Pong>();
    b.add(processor("echo", {.inputs = {in}, .outputs = {out}},
                    [ping_in](ProcessorContext& ctx, std::span<const ItemView> items) {
                      for (const ItemView& v : items) {
                        if (ping_in) ctx.post(Pong(v->as<Ping>().n + 1));
                        else ctx.post(Ping(v->as<Pong>().n + 1));
                      }
                    }));
    return b.build();
  }

  PingPong() {
    mission = echo("mission", clock, pool, false);
    physical = echo("physical", clock, pool, true);
    physical->link(*mission, {type_of<Pong>()}, LinkPolicy::every_item);
    mission->link(*physical, {type_of<Ping>()}, LinkPolicy::every_item);
  }
};

TEST(FreeRunning, DestroyingALinkTargetWhileItsSourceForwardsRemovesTheLink) {
  for (int round = 0; round < 30; ++round) {
    PingPong w;
    for (int n = 0; n < 4; ++n) w.physical->post(Ping(0));
    while (w.physical->stats().forwarded < 50) std::this_thread::yield();  // in full swing
    w.mission.reset();  // the target goes first, with the source's drains forwarding to it
    w.physical->wait_idle();  // the ping-pong has stopped: nothing comes back
    const std::uint64_t forwarded = w.physical->stats().forwarded;
    w.physical->post(Ping(0));
    w.physical->wait_idle();
    EXPECT_EQ(w.physical->stats().forwarded, forwarded) << "round " << round;  // the link is gone
    EXPECT_GT(w.physical->stats().posted, forwarded);
  }
}

// A forward is counted in its target until it has been delivered, and the target waits for
// the count before it goes. Delivering one can throw (here the target's observer does): the
// exception reaches whoever posted, and the forward still counts as delivered.
TEST(FreeRunning, AnObserverThrowingInALinkTargetReachesThePosterAndTheTargetCanStillGo) {
  AgentClock clock;
  ThreadPoolExecutor pool(1);
  const auto build = [&](const std::string& name) {
    return WorkspaceBuilder(name, clock, pool).set_scheduling(Scheduling::free_running).accept_external<Ping>().build();
  };
  auto source = build("physical");
  auto target = build("mission");
  source->link(*target, {type_of<Ping>()}, LinkPolicy::every_item);
  target->observe(type_of<Ping>(), [](const ItemView&) { throw std::runtime_error("observer failed"); });
  EXPECT_THROW(source->post(Ping(1)), std::runtime_error);
  EXPECT_EQ(source->stats().forwarded, 1u);
  EXPECT_EQ(target->stats().posted, 1u);  // committed before its observer threw

  std::atomic<bool> gone{false};
  std::thread destroy([&] {
    target.reset();
    gone = true;
  });
  for (int i = 0; i < 1000 && !gone; ++i) std::this_thread::sleep_for(10ms);
  if (!gone) {
    destroy.detach();  // stuck for good; failing beats hanging the suite
    FAIL() << "destroying the target waits for a forward that was delivered";
  }
  destroy.join();
  source->post(Ping(2));  // the link went with the target
  EXPECT_EQ(source->stats().forwarded, 1u);
}

// Runs f on a thread of its own; false when it has not returned within 10 s (the thread is
// then left behind, blocked: failing beats hanging the suite).
bool returns_in_time(std::function<void()> f) {
  auto done = std::make_shared<std::atomic<bool>>(false);
  std::thread t([f = std::move(f), done] {
    f();
    *done = true;
  });
  const auto until = std::chrono::steady_clock::now() + 10s;
  while (!*done && std::chrono::steady_clock::now() < until) std::this_thread::sleep_for(2ms);
  if (!*done) {
    t.detach();
    return false;
  }
  t.join();
  return true;
}

// ws->wait_idle() in time; if not, ws is let go of undestroyed (its destructor would wait too).
bool idle_in_time(std::unique_ptr<Workspace>& ws) {
  if (returns_in_time([w = ws.get()] { w->wait_idle(); })) return true;
  (void)ws.release();
  return false;
}

bool destroyed_in_time(std::unique_ptr<Workspace>& ws) {
  return returns_in_time([w = ws.release()] { delete w; });
}

// The numbers of the pongs an observer was called with, in order (from any thread), before it
// throws for those that `fails` says.
struct ThrowingPongObserver {
  explicit ThrowingPongObserver(std::function<bool(int)> f) : fails(std::move(f)) {}
  std::function<bool(int)> fails;
  std::mutex mutex;
  std::vector<int> seen;
  void operator()(const ItemView& v) {
    const int n = v->as<Pong>().n;
    {
      std::lock_guard lock(mutex);
      seen.push_back(n);
    }
    if (fails(n)) throw std::runtime_error(n % 2 ? "odd pong" : "observer failed");
  }
  std::vector<int> numbers() {
    std::lock_guard lock(mutex);
    return seen;
  }
};

// The observers of a processor's posts run on the drain that committed them, where no caller
// can take what they throw: it counts as that processor's error, and the workspace carries on
// (its drain ends, so wait_idle() returns and the workspace can go).
TEST(FreeRunning, AnObserverThrowingOnADrainIsTheProcessorsErrorAndTheWorkspaceCarriesOn) {
  AgentClock clock;
  ThreadPoolExecutor pool(2);
  MemoryTraceSink sink;
  auto ws = WorkspaceBuilder("physical", clock, pool)
                .set_scheduling(Scheduling::free_running)
                .set_trace(&sink, kTraceError)
                .accept_external<Ping>()
                .add(echo_pings_as_pongs())
                .build();
  ThrowingPongObserver observer([](int n) { return n % 2 == 1; });
  ws->observe(type_of<Pong>(), [&](const ItemView& v) { observer(v); });
  for (int n = 0; n < 6; ++n) {
    ws->post(Ping(n));
    ASSERT_TRUE(idle_in_time(ws)) << "wait_idle() does not return after an observer threw on a drain (ping " << n << ")";
  }
  EXPECT_EQ(observer.numbers(), (std::vector<int>{0, 1, 2, 3, 4, 5}));
  const WorkspaceStats s = ws->stats();
  EXPECT_EQ(s.invocations, 6u);
  EXPECT_EQ(s.processor_errors, 3u);
  const auto lines = sink.lines();
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_NE(lines[0].find(R"("ev":"error","proc":"echo","what":"odd pong")"), std::string::npos) << lines[0];
  EXPECT_TRUE(destroyed_in_time(ws));
}

// The same for a link target's observer: the forward is delivered from the source's drain.
TEST(FreeRunning, ALinkTargetsObserverThrowingOnADrainIsTheProcessorsErrorAndBothCanGo) {
  AgentClock clock;
  ThreadPoolExecutor pool(2);
  auto source = WorkspaceBuilder("physical", clock, pool)
                    .set_scheduling(Scheduling::free_running)
                    .accept_external<Ping>()
                    .add(echo_pings_as_pongs())
                    .build();
  auto target = WorkspaceBuilder("mission", clock, pool)
                    .set_scheduling(Scheduling::free_running)
                    .accept_external<Pong>()
                    .build();
  source->link(*target, {type_of<Pong>()}, LinkPolicy::every_item);
  target->observe(type_of<Pong>(), [](const ItemView&) { throw std::runtime_error("observer failed"); });
  for (int n = 0; n < 3; ++n) {
    source->post(Ping(n));
    if (!idle_in_time(source)) {
      (void)target.release();  // it would wait for the source's lost drain
      FAIL() << "wait_idle() does not return after a link target's observer threw (ping " << n << ")";
    }
  }
  EXPECT_EQ(source->stats().processor_errors, 3u);
  EXPECT_EQ(source->stats().forwarded, 3u);
  EXPECT_EQ(target->stats().posted, 3u);  // committed before its observer threw
  EXPECT_TRUE(destroyed_in_time(target)) << "the link target";
  EXPECT_TRUE(destroyed_in_time(source)) << "the source";
}

// A processor that reads the workspace has its posts committed first, and their observers run
// in its invocation: what they throw is its error. What the commit left to do after the throw
// (an observation not made, a task to submit) is not carried out again by its next commit.
TEST(FreeRunning, AnObserverThrowingInAnInvocationIsTheProcessorsErrorAndNothingIsRedone) {
  AgentClock clock;
  ThreadPoolExecutor pool(2);
  std::atomic<int> consumed{0};
  auto ws = WorkspaceBuilder("physical", clock, pool)
                .set_scheduling(Scheduling::free_running)
                .accept_external<Ping>()
                .add(processor("reader",
                               {.inputs = {type_of<Ping>()}, .queries = {type_of<Pong>()},
                                .outputs = {type_of<Pong>()}},
                               [](ProcessorContext& ctx, std::span<const ItemView> in) {
                                 ctx.post(Pong(in[0]->as<Ping>().n));
                                 (void)ctx.items<Pong>();  // commits the post: the observer throws here
                               }))
                .add(processor("consumer", {.inputs = {type_of<Pong>()}},
                               [&](ProcessorContext&, std::span<const ItemView> in) {
                                 consumed += static_cast<int>(in.size());
                               }))
                .build();
  ThrowingPongObserver observer([](int) { return true; });
  ws->observe(type_of<Pong>(), [&](const ItemView& v) { observer(v); });
  constexpr int kPings = 8;
  for (int n = 0; n < kPings; ++n) {
    ws->post(Ping(n));
    ASSERT_TRUE(idle_in_time(ws)) << "wait_idle() does not return (ping " << n << ")";
    EXPECT_EQ(consumed.load(), n + 1) << "idle before the consumer had run";
  }
  EXPECT_EQ(observer.numbers(), (std::vector<int>{0, 1, 2, 3, 4, 5, 6, 7}));  // each once, in order
  const WorkspaceStats s = ws->stats();
  EXPECT_EQ(s.processor_errors, static_cast<std::uint64_t>(kPings));
  EXPECT_EQ(s.invocations, 2u * kPings);
  EXPECT_TRUE(destroyed_in_time(ws));
}

TEST(FreeRunning, DestroyingTheWorkspaceWaitsForItsRunningTasks) {
  AgentClock clock;
  ThreadPoolExecutor pool(2);
  std::atomic<int> finished{0};
  Gate started;
  {
    auto ws = WorkspaceBuilder("physical", clock, pool)
                  .set_scheduling(Scheduling::free_running)
                  .accept_external<Ping>()
                  .add(processor("slow", {.inputs = {type_of<Ping>()}},
                                 [&](ProcessorContext&, auto) {
                                   started.open();
                                   std::this_thread::sleep_for(30ms);
                                   ++finished;
                                 }))
                  .build();
    ws->post(Ping());
    started.wait();  // opened by the processor: it is running
  }
  EXPECT_EQ(finished.load(), 1);
}

// Items whose last references go on other threads while their workspace is being destroyed
// (the workspace's item memory is freed by whichever of them lets go of the last item; see
// src/cranium/src/item_pool.hpp). ThreadSanitizer checks the hand-over; AddressSanitizer
// and its leak check that the memory is freed once, after the last item.
TEST(FreeRunning, ItemsLetGoOnOtherThreadsWhileTheirWorkspaceIsDestroyed) {
  for (int repeat = 0; repeat < 20; ++repeat) {
    AgentClock clock;
    ThreadPoolExecutor pool(2);
    std::mutex seen_mutex;
    std::vector<ItemView> seen;
    auto ws = WorkspaceBuilder("physical", clock, pool)
                  .set_scheduling(Scheduling::free_running)
                  .accept_external<Ping>()
                  .add(echo_pings_as_pongs())
                  .build();
    ws->observe(type_of<Pong>(), [&](const ItemView& v) {
      std::lock_guard lock(seen_mutex);
      seen.push_back(v);
    });
    for (int i = 0; i < 400; ++i) ws->post(Ping(i));
    ws->wait_idle();
    std::vector<ItemView> halves[2];
    {
      std::lock_guard lock(seen_mutex);
      ASSERT_EQ(seen.size(), 400u);
      for (std::size_t k = 0; k < seen.size(); ++k) halves[k % 2].push_back(seen[k]);
      seen.clear();
    }
    std::atomic<bool> go{false};
    std::atomic<int> wrong{0};
    const auto let_go = [&](std::vector<ItemView>& items) {
      while (!go.load()) std::this_thread::yield();
      while (!items.empty()) {
        if (items.back()->as<Pong>().n < 0 || items.back()->as<Pong>().n >= 400) ++wrong;
        items.pop_back();
      }
    };
    std::thread a(let_go, std::ref(halves[0]));
    std::thread b(let_go, std::ref(halves[1]));
    go = true;
    ws.reset();
    a.join();
    b.join();
    EXPECT_EQ(wrong.load(), 0);
  }
}

}  // namespace
}  // namespace cranium

// cranium_bench: CRANIUM's figures, medians of repeated runs, in one run.
//   (a) processor invocations per second, free running and rounds, 10 / 1,000 / 10,000
//       trivial processors on 1 and 2 workers
//   (b) post-to-consumer latency, p50 and p99 (free running)
//   (c) time to recompute activations after a context command, 1,000 to 100,000 items
//   (d) the (a) workload through a minimal baseline queue, and the ratio to it
//
// The workload: P relay processors in K rings (a relay reads its own type and posts the next
// relay's), one token per ring, each token travelling a fixed number of hops. A relay's work
// is trivial: it reposts the token it gets. One token per ring, because tokens sharing a ring
// catch each other up and travel as one batch, and invocations would count batches.
//
// Usage: cranium_bench [--quick] [--only a|b|c] [--processors N] [--workers N]
//                      [--side engine|baseline]
//   --only runs one part ((a) includes (d)); --processors and --workers restrict (a) to one
//   configuration (for profiling: perf stat -e instructions cranium_bench --only a ...).
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <cranium/cranium.hpp>

#include "baseline_queue.hpp"

namespace cranium::bench {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double percentile(std::vector<double>& v, double p) {
  std::sort(v.begin(), v.end());
  const auto i = static_cast<std::size_t>(p * static_cast<double>(v.size() - 1) + 0.5);
  return v[std::min(i, v.size() - 1)];
}

struct Token : Payload {
  static constexpr std::string_view kTypeName = "token";
  int hops = 0;
  Clock::time_point stamp;
  Token(int h, Clock::time_point s) : hops(h), stamp(s) {}
};

// Item types made at run time: one per relay.
class RingTypes {
 public:
  explicit RingTypes(std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) names_.push_back("relay_input_" + std::to_string(i));
    for (std::size_t i = 0; i < n; ++i) keys_.push_back(TypeKey{names_[i], Signal::none});
  }
  ItemType operator[](std::size_t i) const { return &keys_[i % keys_.size()]; }

 private:
  std::deque<std::string> names_;
  std::deque<TypeKey> keys_;
};

// Reposts each token onward until its hops run out; optionally records hop latencies.
class Relay final : public SpecializedProcessor {
 public:
  Relay(std::string name, ItemType in, ItemType out, bool timed)
      : SpecializedProcessor(std::move(name)), in_(in), out_(out), timed_(timed) {}
  Ports ports() const override { return {.inputs = {in_}, .queries = {}, .outputs = {out_}}; }
  void process(ProcessorContext& ctx, std::span<const ItemView> inputs) override {
    for (const ItemView& v : inputs) {
      const auto& token = static_cast<const Token&>(*v->payload);
      const Clock::time_point now = timed_ ? Clock::now() : Clock::time_point{};
      if (timed_) latencies_us.push_back(std::chrono::duration<double, std::micro>(now - token.stamp).count());
      if (token.hops > 0) ctx.post(out_, std::make_shared<const Token>(token.hops - 1, now), {});
    }
  }
  std::vector<double> latencies_us;  // touched only by process(), never on two threads at once

 private:
  ItemType in_, out_;
  bool timed_;
};

struct RingResult {
  double seconds = 0;
  std::uint64_t invocations = 0;
  std::uint64_t delivered = 0;
  std::vector<double> latencies_us;
};

struct RingSpec {
  std::size_t processors = 1000;
  std::size_t rings = 16;  // at most one per processor
  int hops = 20000;
  bool timed = false;
  // Items are evicted in steady state (a run posts several times this many). It is large
  // enough that a token waiting at a relay whose worker the OS has descheduled for a few
  // milliseconds is not the oldest item yet: evicted input is not delivered, by design.
  std::size_t capacity = 100000;
  std::size_t ring_count() const { return std::min(rings, processors); }
  std::size_t ring_length() const { return processors / ring_count(); }
  // the relay after relay i in its ring
  std::size_t next(std::size_t i) const {
    const std::size_t length = ring_length();
    return (i / length) * length + (i % length + 1) % length;
  }
  std::size_t start(std::size_t ring) const { return ring * ring_length(); }
  std::size_t relays() const { return ring_count() * ring_length(); }
};

// One run of the ring through the engine.
RingResult run_ring(const RingSpec& spec, Scheduling scheduling, Executor& executor) {
  const RingTypes types(spec.relays());
  AgentClock clock;
  WorkspaceParams params;
  params.capacity = spec.capacity;
  WorkspaceBuilder b("bench", clock, executor);
  b.set_scheduling(scheduling).set_params(params);
  std::vector<Relay*> relays;
  for (std::size_t i = 0; i < spec.relays(); ++i) {
    auto relay = std::make_unique<Relay>("relay_" + std::to_string(i), types[i], types[spec.next(i)],
                                         spec.timed);
    relays.push_back(relay.get());
    b.add(std::move(relay));
  }
  std::vector<ItemType> starts;
  for (std::size_t ring = 0; ring < spec.ring_count(); ++ring) {
    starts.push_back(types[spec.start(ring)]);
    b.accept_external(starts.back());
  }
  auto ws = b.build();

  const Clock::time_point start = Clock::now();
  for (const ItemType t : starts) ws->post(t, std::make_shared<const Token>(spec.hops, Clock::now()));
  if (scheduling == Scheduling::free_running) {
    ws->wait_idle();
  } else {
    while (ws->run_cycle().rounds > 0) {
    }
  }
  RingResult r;
  r.seconds = seconds_since(start);
  r.invocations = ws->stats().invocations;
  r.delivered = ws->stats().delivered;
  const std::uint64_t expected = static_cast<std::uint64_t>(spec.ring_count()) * (spec.hops + 1);
  if (r.delivered != expected) {
    std::printf("    note: %llu of %llu deliveries: tokens were evicted while waiting\n",
                static_cast<unsigned long long>(r.delivered), static_cast<unsigned long long>(expected));
  }
  for (Relay* relay : relays) {
    r.latencies_us.insert(r.latencies_us.end(), relay->latencies_us.begin(), relay->latencies_us.end());
  }
  return r;
}

// The same ring through the baseline: one std::function per token hop.
double run_baseline_ring(const RingSpec& spec, std::size_t workers) {
  const std::uint64_t total = static_cast<std::uint64_t>(spec.ring_count()) * (spec.hops + 1);
  std::atomic<std::uint64_t> done{0};
  std::mutex finished_mutex;
  std::condition_variable finished;
  Clock::time_point start;
  {
    BaselineQueue queue(workers);
    std::function<void(std::size_t, std::shared_ptr<const Token>)> relay;
    relay = [&](std::size_t i, std::shared_ptr<const Token> token) {
      if (token->hops > 0) {
        auto next = std::make_shared<const Token>(token->hops - 1, Clock::time_point{});
        queue.push([&relay, j = spec.next(i), next] { relay(j, next); });
      }
      if (done.fetch_add(1) + 1 == total) {
        std::lock_guard lock(finished_mutex);
        finished.notify_all();
      }
    };
    start = Clock::now();
    for (std::size_t ring = 0; ring < spec.ring_count(); ++ring) {
      auto token = std::make_shared<const Token>(spec.hops, Clock::now());
      queue.push([&relay, i = spec.start(ring), token] { relay(i, token); });
    }
    std::unique_lock lock(finished_mutex);
    finished.wait(lock, [&] { return done.load() == total; });
  }
  return static_cast<double>(total) / seconds_since(start);
}

struct Options {
  bool quick = false;
  char only = 0;               // 'a', 'b' or 'c'; 0: all
  std::size_t processors = 0;  // 0: 10, 1,000 and 10,000
  std::size_t workers = 0;     // 0: 1 and 2 (and the rounds executors)
  bool engine = true;          // --side engine|baseline: run only one side of (a)/(d)
  bool baseline = true;
};

// (a) and (d)
void throughput(int repeats, int hops, const Options& options) {
  std::printf("\n(a) invocations per second: trivial relays in 16 rings (10 with 10 relays), a token per ring, %d hops each\n", hops);
  std::printf("    (d) baseline: mutex + condition-variable queue of std::function, same workload\n");
  std::printf("%10s %8s %13s | %14s %14s %14s | %14s %7s\n", "processors", "workers", "mode",
              "invocations/s", "deliveries/s", "items/invoc.", "baseline/s", "ratio");
  for (const std::size_t processors : {10u, 1000u, 10000u}) {
    if (options.processors != 0 && processors != options.processors) continue;
    for (const std::size_t workers : {1u, 2u}) {
      if (options.workers != 0 && workers != options.workers) continue;
      RingSpec spec;
      spec.processors = processors;
      spec.hops = hops;
      std::vector<double> inv, del, base;
      for (int r = 0; r < repeats; ++r) {
        if (options.engine) {
          ThreadPoolExecutor pool(workers);
          const RingResult res = run_ring(spec, Scheduling::free_running, pool);
          inv.push_back(static_cast<double>(res.invocations) / res.seconds);
          del.push_back(static_cast<double>(res.delivered) / res.seconds);
        }
        if (options.baseline) base.push_back(run_baseline_ring(spec, workers));
      }
      if (inv.empty()) inv = del = {0.0};
      if (base.empty()) base = {0.0};
      const double baseline = median(base);
      std::printf("%10zu %8zu %13s | %14.0f %14.0f %14.2f | %14.0f %7.2f\n", processors, workers,
                  "free_running", median(inv), median(del), median(del) / median(inv), baseline,
                  median(del) / baseline);
    }
    for (const std::size_t workers : {0u, 1u, 2u}) {  // 0: SequentialExecutor
      if (options.workers != 0) continue;  // one free-running configuration only
      RingSpec spec;
      spec.processors = processors;
      spec.hops = hops / 4;
      std::vector<double> inv, del;
      for (int r = 0; r < repeats; ++r) {
        std::unique_ptr<Executor> executor;
        if (workers == 0) executor = std::make_unique<SequentialExecutor>();
        else executor = std::make_unique<ThreadPoolExecutor>(workers);
        const RingResult res = run_ring(spec, Scheduling::rounds, *executor);
        inv.push_back(static_cast<double>(res.invocations) / res.seconds);
        del.push_back(static_cast<double>(res.delivered) / res.seconds);
      }
      std::printf("%10zu %8s %13s | %14.0f %14.0f %14.2f |\n", processors,
                  workers == 0 ? "seq" : std::to_string(workers).c_str(), "rounds", median(inv),
                  median(del), median(del) / median(inv));
    }
  }
  std::printf("    ratio = engine deliveries/s over baseline tasks/s (one token hop each)\n");
}

// (b)
void latency(int samples) {
  std::printf("\n(b) post-to-consumer latency, free running (microseconds)\n");
  {
    // idle: one consumer; each post waits until it has been consumed
    ThreadPoolExecutor pool(2);
    AgentClock clock;
    const RingTypes types(2);
    auto relay = std::make_unique<Relay>("consumer", types[0], types[1], true);
    Relay* consumer = relay.get();
    auto ws = WorkspaceBuilder("bench", clock, pool)
                  .set_scheduling(Scheduling::free_running)
                  .accept_external(types[0])
                  .add(std::move(relay))
                  .build();
    for (int i = 0; i < samples; ++i) {
      ws->post(types[0], std::make_shared<const Token>(0, Clock::now()));
      ws->wait_idle();
    }
    std::vector<double> l = consumer->latencies_us;
    std::printf("    outside post -> consumer, idle pool of 2:   p50 %8.1f   p99 %8.1f   (%zu samples)\n",
                percentile(l, 0.5), percentile(l, 0.99), l.size());
  }
  for (const std::size_t workers : {1u, 2u}) {
    // loaded: processor-to-processor hops while the ring is busy
    ThreadPoolExecutor pool(workers);
    RingSpec spec;
    spec.processors = 1000;
    spec.hops = samples * 4;
    spec.timed = true;
    RingResult r = run_ring(spec, Scheduling::free_running, pool);
    std::printf("    processor -> processor, 1,000 relays in 16 rings, %zu worker(s): p50 %8.1f   p99 %8.1f   (%zu samples)\n",
                workers, percentile(r.latencies_us, 0.5), percentile(r.latencies_us, 0.99),
                r.latencies_us.size());
  }
}

// (c)
void recompute(int repeats) {
  std::printf("\n(c) recompute after a context command (median of %d, milliseconds)\n", repeats);
  for (const std::size_t n : {1000u, 10000u, 100000u}) {
    ThreadPoolExecutor pool(1);
    AgentClock clock;
    WorkspaceParams params;
    params.capacity = n;
    const RingTypes types(1);
    auto ws = WorkspaceBuilder("bench", clock, pool)
                  .set_scheduling(Scheduling::free_running)
                  .set_params(params)
                  .accept_external(types[0])
                  .build();
    Random rng(1);
    for (std::size_t i = 0; i < n; ++i) {
      PostOptions o;
      o.index.add_referent({rng.uniform(-5, 5), rng.uniform(-5, 5), 0.0});
      if (i % 2) o.index.add_referent({rng.uniform(-5, 5), rng.uniform(-5, 5), 0.0});
      ws->post(types[0], std::make_shared<const Token>(0, Clock::time_point{}), std::move(o));
    }
    clock.advance_to(500);
    std::vector<double> ms;
    for (int r = 0; r < repeats; ++r) {
      ContextCommand c;
      c.target.add_referent({rng.uniform(-5, 5), rng.uniform(-5, 5), 0.0});
      c.kernel = Kernel{r % 2 ? Kernel::Shape::gaussian : Kernel::Shape::inverse, 2.0};
      const Clock::time_point start = Clock::now();
      ws->command(c);
      ms.push_back(seconds_since(start) * 1e3);
    }
    std::printf("    %7zu items: %8.3f ms\n", n, median(ms));
  }
}

}  // namespace
}  // namespace cranium::bench

int main(int argc, char** argv) {
  cranium::bench::Options options;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const bool has_value = i + 1 < argc;
    if (arg == "--quick") {
      options.quick = true;
    } else if (arg == "--only" && has_value && std::strlen(argv[i + 1]) == 1 &&
               std::strchr("abc", argv[i + 1][0]) != nullptr) {
      options.only = argv[++i][0];
    } else if (arg == "--side" && has_value &&
               (std::strcmp(argv[i + 1], "engine") == 0 || std::strcmp(argv[i + 1], "baseline") == 0)) {
      options.engine = std::strcmp(argv[++i], "engine") == 0;
      options.baseline = !options.engine;
    } else if ((arg == "--processors" || arg == "--workers") && has_value &&
               std::strtoul(argv[i + 1], nullptr, 10) > 0) {
      (arg == "--processors" ? options.processors : options.workers) = std::strtoul(argv[++i], nullptr, 10);
    } else {
      std::fprintf(stderr,
                   "cranium_bench: unexpected argument '%s'; expected --quick, --only a|b|c, "
                   "--processors N, --workers N or --side engine|baseline\n",
                   arg.c_str());
      return 2;
    }
  }
  const int repeats = options.quick ? 3 : 5;
  std::printf("cranium_bench: %u hardware threads; medians of %d runs%s\n",
              std::thread::hardware_concurrency(), repeats, options.quick ? " (--quick)" : "");
  if (options.only == 0 || options.only == 'a') {
    cranium::bench::throughput(repeats, options.quick ? 5000 : 20000, options);
  }
  if (options.only == 0 || options.only == 'b') cranium::bench::latency(options.quick ? 2000 : 10000);
  if (options.only == 0 || options.only == 'c') cranium::bench::recompute(options.quick ? 5 : 15);
  return 0;
}

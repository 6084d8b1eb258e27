// cranium_bench: CRANIUM's figures, medians of repeated runs, in one run.
//   (a) processor invocations per second, free running and rounds, 10 / 1,000 / 10,000
//       trivial processors on 1 and 2 workers (interleaved runs)
//   (b) post-to-consumer latency, p50 and p99 (free running)
//   (c) time to recompute activations after a context command, 1,000 to 100,000 items
//   (d) the (a) workload through a minimal baseline queue, and the ratio to it
//   (e) the parallel workload: relays that each compute for 2, 10 or 50 microseconds per
//       invocation, 1,000 and 10,000 of them with 100 tokens in flight, free running and
//       rounds; one line per case, `speedup MODE work_us=W processors=P: S`, S being the
//       2-worker throughput over the 1-worker throughput of runs interleaved in this run
// and, when every part ran, the targets with what was measured against each.
// The workload is in ring_workload.hpp.
//
// Usage: cranium_bench [--quick] [--only a|b|c|e] [--processors 10|1000|10000] [--workers N] [--mode M]
//                      [--side engine|baseline] [--work-us 2|10|50] [--repeats N] [--hops N]
//   --only runs one part ((a) includes (d)); --processors restricts (a) and (e), --workers
//   restricts (a) to one configuration (free running, or --mode rounds|free_running) and
//   --work-us (e) to one work size;
//   --repeats sets the runs of each figure of (a), (c) and (e), --hops (a)'s hops per token (for profiling, e.g.
//   instructions per invocation in steady state, where items are evicted:
//   valgrind --tool=callgrind cranium_bench --only a --processors 1000 --workers 1
//   --side engine --repeats 1 --hops 20000, then run_drain's inclusive cost over the
//   invocations printed).
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <cranium/cranium.hpp>

#include "baseline_queue.hpp"
#include "ring_workload.hpp"

namespace cranium::bench {
namespace {

double percentile(std::vector<double>& v, double p) {
  std::sort(v.begin(), v.end());
  const auto i = static_cast<std::size_t>(p * static_cast<double>(v.size() - 1) + 0.5);
  return v[std::min(i, v.size() - 1)];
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
  char only = 0;               // 'a', 'b', 'c' or 'e'; 0: all
  std::size_t processors = 0;  // 0: every size of (a) and (e)
  std::size_t workers = 0;     // 0: 1 and 2 (and the rounds executors)
  std::optional<Scheduling> mode;  // --mode: (a)'s one mode with --workers (default free running)
  bool engine = true;          // --side engine|baseline: run only one side of (a)/(d)
  bool baseline = true;
  double work_us = 0;          // 0: every work size of (e)
  int repeats = 0;             // runs of each figure of (a), (c), (e); 0: 5 (3 with --quick; (c): 15, 5)
  int hops = 0;                // (a)'s; 0: 20000 (5000 with --quick)
};

// What the targets are checked against (the table), as measured.
struct Figures {
  std::optional<double> free_1000[3];    // trivial relays, 1,000 processors, by workers
  std::optional<double> rounds_1000[3];
  std::optional<double> recompute_100k_ms;
  std::optional<double> speedup[2][2];   // [free running, rounds][work_us 10, 2], 1,000 processors
};

std::unique_ptr<Executor> executor_for(std::size_t workers) {
  if (workers == 0) return std::make_unique<SequentialExecutor>();
  return std::make_unique<ThreadPoolExecutor>(workers);
}

// (a) and (d)
void throughput(int repeats, int hops, const Options& options, Figures& figures) {
  std::printf("\n(a) invocations per second: trivial relays in 16 rings (10 with 10 relays), a token per ring, %d hops each\n", hops);
  std::printf("    (d) baseline: mutex + condition-variable queue of std::function, same workload\n");
  std::printf("    cpu ns/inv.: the process's CPU time per invocation (steady under load with 1 worker; with 2 it\n"
              "    counts idle workers' spinning too)\n");
  std::printf("%10s %8s %13s | %14s %14s %11s %11s | %14s %7s\n", "processors", "workers", "mode",
              "invocations/s", "deliveries/s", "items/inv.", "cpu ns/inv.", "baseline/s", "ratio");
  for (const std::size_t processors : {10u, 1000u, 10000u}) {
    if (options.processors != 0 && processors != options.processors) continue;
    // the worker counts of one mode are run in turn in each repeat, so that a change in the
    // machine's load falls on all of them alike
    const auto run_mode = [&](Scheduling mode, std::vector<std::size_t> worker_counts, int mode_hops) {
      RingSpec spec;
      spec.processors = processors;
      spec.hops = mode_hops;
      const std::size_t n = worker_counts.size();
      std::vector<std::vector<double>> inv(n), del(n), base(n), cpu(n);
      for (int r = 0; r < repeats; ++r) {
        for (std::size_t w = 0; w < n; ++w) {
          if (options.engine) {
            const std::unique_ptr<Executor> executor = executor_for(worker_counts[w]);
            const RingResult res = run_ring(spec, mode, *executor);
            inv[w].push_back(res.invocations_per_s());
            del[w].push_back(static_cast<double>(res.delivered) / res.seconds);
            cpu[w].push_back(res.cpu_seconds * 1e9 / static_cast<double>(res.invocations));
          }
          if (mode == Scheduling::free_running && options.baseline) {
            base[w].push_back(run_baseline_ring(spec, worker_counts[w]));
          }
        }
      }
      for (std::size_t w = 0; w < n; ++w) {
        if (inv[w].empty()) inv[w] = del[w] = cpu[w] = {0.0};
        const std::string workers = worker_counts[w] == 0 ? "seq" : std::to_string(worker_counts[w]);
        const char* name = mode == Scheduling::free_running ? "free_running" : "rounds";
        std::printf("%10zu %8s %13s | %14.0f %14.0f %11.2f %11.0f |", processors, workers.c_str(), name,
                    median(inv[w]), median(del[w]), median(del[w]) / median(inv[w]), median(cpu[w]));
        if (mode == Scheduling::free_running) {
          const double baseline = base[w].empty() ? 0.0 : median(base[w]);
          std::printf(" %14.0f %7.2f", baseline, baseline > 0 ? median(del[w]) / baseline : 0.0);
        }
        std::printf("\n");
        if (processors == 1000 && options.engine) {
          auto& row = mode == Scheduling::free_running ? figures.free_1000 : figures.rounds_1000;
          row[worker_counts[w]] = median(inv[w]);
        }
      }
    };
    if (options.workers != 0) {
      // one configuration only
      const Scheduling mode = options.mode.value_or(Scheduling::free_running);
      run_mode(mode, {options.workers}, mode == Scheduling::rounds ? hops / 4 : hops);
      continue;
    }
    run_mode(Scheduling::free_running, {1, 2}, hops);
    run_mode(Scheduling::rounds, {0, 1, 2}, hops / 4);  // 0: SequentialExecutor
  }
  std::printf("    ratio = engine deliveries/s over baseline tasks/s (one token hop each)\n");
}

// (e)
void parallel_workload(int repeats, double seconds_per_run, const Options& options, Figures& figures) {
  constexpr std::size_t kTokens = 100;
  std::printf("\n(e) parallel workload: relays computing for W microseconds per invocation (kernel: %.2f ns an iteration), "
              "%zu tokens in flight, 1 and 2 workers interleaved; invocations/s\n",
              kernel_ns_per_iteration(), kTokens);
  for (const Scheduling mode : {Scheduling::free_running, Scheduling::rounds}) {
    const char* name = mode == Scheduling::free_running ? "free_running" : "rounds";
    for (const double work_us : {2.0, 10.0, 50.0}) {
      if (options.work_us != 0 && work_us != options.work_us) continue;
      for (const std::size_t processors : {1000u, 10000u}) {
        if (options.processors != 0 && processors != options.processors) continue;
        RingSpec spec;
        spec.processors = processors;
        spec.rings = kTokens;
        spec.work_iterations = kernel_iterations_for(work_us);
        // about seconds_per_run on one worker
        spec.hops = std::max(10, static_cast<int>(seconds_per_run * 1e6 / work_us / static_cast<double>(kTokens)));
        std::vector<double> one, two;
        for (int r = 0; r < repeats; ++r) {
          for (const std::size_t workers : {1u, 2u}) {
            ThreadPoolExecutor pool(workers);
            (workers == 1 ? one : two).push_back(run_ring(spec, mode, pool).invocations_per_s());
          }
        }
        const double s = median(two) / median(one);
        std::printf("    %-12s work_us=%-2.0f processors=%-5zu hops=%-5d 1 worker %9.0f/s, 2 workers %9.0f/s\n", name,
                    work_us, processors, spec.hops, median(one), median(two));
        std::printf("speedup %s work_us=%.0f processors=%zu: %.2f\n", name, work_us, processors, s);
        std::fflush(stdout);
        const int w = work_us == 10.0 ? 0 : work_us == 2.0 ? 1 : -1;
        if (processors == 1000 && w >= 0) figures.speedup[mode == Scheduling::rounds][w] = s;
      }
    }
  }
}

// The targets (2-core machine), each beside what this run measured.
void targets(const Figures& f) {
  std::printf("\ntargets (issue 17), as measured in this run:\n");
  const auto line = [](const std::string& what, bool met, const std::string& measured) {
    std::printf("  %-72s %-8s %s\n", what.c_str(), met ? "met" : "NOT met", measured.c_str());
  };
  const auto fmt = [](const char* format, auto... v) {
    char buffer[160];
    std::snprintf(buffer, sizeof buffer, format, v...);
    return std::string(buffer);
  };
  const char* modes[] = {"free_running", "rounds"};
  for (int m = 0; m < 2; ++m) {
    for (int w = 0; w < 2; ++w) {
      const double bound = w == 0 ? 1.8 : 1.5;
      const auto& s = f.speedup[m][w];
      if (!s) continue;
      line(fmt("speedup %s work_us=%d processors=1000 >= %.1f", modes[m], w == 0 ? 10 : 2, bound), *s >= bound,
           fmt("%.2f", *s));
    }
  }
  if (f.free_1000[1] && f.free_1000[2]) {
    line("trivial relays, 1000 processors, free running: >= 5 M/s on 1 worker", *f.free_1000[1] >= 5e6,
         fmt("%.2f M/s", *f.free_1000[1] / 1e6));
    line("  and 2 workers not slower than 1", *f.free_1000[2] >= *f.free_1000[1],
         fmt("%.2f M/s (x%.2f)", *f.free_1000[2] / 1e6, *f.free_1000[2] / *f.free_1000[1]));
  }
  if (f.rounds_1000[1] && f.rounds_1000[2]) {
    line("trivial relays, 1000 processors, rounds: >= 2 M/s on 1 worker", *f.rounds_1000[1] >= 2e6,
         fmt("%.2f M/s", *f.rounds_1000[1] / 1e6));
    line("  and 2 workers not slower than 1", *f.rounds_1000[2] >= *f.rounds_1000[1],
         fmt("%.2f M/s (x%.2f)", *f.rounds_1000[2] / 1e6, *f.rounds_1000[2] / *f.rounds_1000[1]));
  }
  if (f.recompute_100k_ms) {
    line("recompute after a context command, 100,000 items: <= 2 ms", *f.recompute_100k_ms <= 2.0,
         fmt("%.3f ms", *f.recompute_100k_ms));
  }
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
void recompute(int repeats, Figures& figures) {
  std::printf("\n(c) recompute after a context command (median of %d, milliseconds; the thread's CPU time beside:\n"
              "    on a busy machine the wall time counts the time the thread waited for a core)\n", repeats);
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
    std::vector<double> ms, cpu_ms;
    for (int r = 0; r < repeats; ++r) {
      ContextCommand c;
      c.target.add_referent({rng.uniform(-5, 5), rng.uniform(-5, 5), 0.0});
      c.kernel = Kernel{r % 2 ? Kernel::Shape::gaussian : Kernel::Shape::inverse, 2.0};
      const double cpu_start = thread_cpu_seconds();
      const Clock::time_point start = Clock::now();
      ws->command(c);
      ms.push_back(seconds_since(start) * 1e3);
      cpu_ms.push_back((thread_cpu_seconds() - cpu_start) * 1e3);
    }
    std::printf("    %7zu items: %8.3f ms   (thread cpu %.3f ms)\n", n, median(ms), median(cpu_ms));
    if (n == 100000) figures.recompute_100k_ms = median(ms);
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
               std::strchr("abce", argv[i + 1][0]) != nullptr) {
      options.only = argv[++i][0];
    } else if (arg == "--side" && has_value &&
               (std::strcmp(argv[i + 1], "engine") == 0 || std::strcmp(argv[i + 1], "baseline") == 0)) {
      options.engine = std::strcmp(argv[++i], "engine") == 0;
      options.baseline = !options.engine;
    } else if (arg == "--processors" && has_value &&
               (std::strcmp(argv[i + 1], "10") == 0 || std::strcmp(argv[i + 1], "1000") == 0 ||
                std::strcmp(argv[i + 1], "10000") == 0)) {
      options.processors = std::strtoul(argv[++i], nullptr, 10);
    } else if (arg == "--workers" && has_value && std::strtoul(argv[i + 1], nullptr, 10) > 0) {
      options.workers = std::strtoul(argv[++i], nullptr, 10);
    } else if (arg == "--mode" && has_value &&
               (std::strcmp(argv[i + 1], "rounds") == 0 || std::strcmp(argv[i + 1], "free_running") == 0)) {
      options.mode = std::strcmp(argv[++i], "rounds") == 0 ? cranium::Scheduling::rounds
                                                            : cranium::Scheduling::free_running;
    } else if (arg == "--work-us" && has_value &&
               (std::strcmp(argv[i + 1], "2") == 0 || std::strcmp(argv[i + 1], "10") == 0 ||
                std::strcmp(argv[i + 1], "50") == 0)) {
      options.work_us = std::strtod(argv[++i], nullptr);
    } else if ((arg == "--repeats" || arg == "--hops") && has_value && std::atoi(argv[i + 1]) > 0) {
      (arg == "--repeats" ? options.repeats : options.hops) = std::atoi(argv[++i]);
    } else {
      std::fprintf(stderr,
                   "cranium_bench: unexpected argument '%s'; expected --quick, --only a|b|c|e, "
                   "--processors 10|1000|10000, --workers N, --mode rounds|free_running, --side engine|baseline, "
                   "--work-us 2|10|50, "
                   "--repeats N or --hops N (N > 0)\n",
                   arg.c_str());
      return 2;
    }
  }
  const int repeats = options.repeats > 0 ? options.repeats : options.quick ? 3 : 5;
  std::printf("cranium_bench: %u hardware threads; medians of %d runs%s\n",
              std::thread::hardware_concurrency(), repeats, options.quick ? " (--quick)" : "");
  cranium::bench::Figures figures;
  if (options.only == 0 || options.only == 'a') {
    cranium::bench::throughput(repeats, options.hops > 0 ? options.hops : options.quick ? 5000 : 20000, options,
                               figures);
  }
  if (options.only == 0 || options.only == 'b') cranium::bench::latency(options.quick ? 2000 : 10000);
  if (options.only == 0 || options.only == 'c') cranium::bench::recompute(options.repeats > 0 ? options.repeats : options.quick ? 5 : 15, figures);
  if (options.only == 0 || options.only == 'e') {
    cranium::bench::parallel_workload(repeats, options.quick ? 0.1 : 0.3, options, figures);
  }
  cranium::bench::targets(figures);
  return 0;
}

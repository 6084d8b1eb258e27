#include "ring_workload.hpp"

#include <algorithm>
#include <cstdio>
#include <ctime>
#include <memory>

namespace cranium::bench {

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

namespace {
double cpu_seconds(clockid_t clock) {
  timespec t{};
  clock_gettime(clock, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}
}  // namespace

double process_cpu_seconds() { return cpu_seconds(CLOCK_PROCESS_CPUTIME_ID); }
double thread_cpu_seconds() { return cpu_seconds(CLOCK_THREAD_CPUTIME_ID); }

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

RingTypes::RingTypes(std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) names_.push_back("relay_input_" + std::to_string(i));
  for (std::size_t i = 0; i < n; ++i) keys_.push_back(TypeKey{names_[i], Signal::none});
}

double kernel(double x, std::uint64_t iterations) {
  for (std::uint64_t i = 0; i < iterations; ++i) x = x * 0.999999 + 1.0 / (1.0 + x * x);
  return x;
}

double kernel_ns_per_iteration() {
  static const double ns = [] {
    constexpr std::uint64_t kIterations = 1 << 18;
    double best = 1e30;
    volatile double sink = 0.0;
    for (int trial = 0; trial < 9; ++trial) {
      const Clock::time_point start = Clock::now();
      sink = sink + kernel(1.0 + trial, kIterations);
      best = std::min(best, seconds_since(start) * 1e9 / static_cast<double>(kIterations));
    }
    return best;
  }();
  return ns;
}

std::uint64_t kernel_iterations_for(double us) {
  return std::max<std::uint64_t>(1, static_cast<std::uint64_t>(us * 1000.0 / kernel_ns_per_iteration() + 0.5));
}

void Relay::process(ProcessorContext& ctx, std::span<const ItemView> inputs) {
  for (const ItemView& v : inputs) {
    const auto& token = static_cast<const Token&>(*v->payload);
    const Clock::time_point now = timed_ ? Clock::now() : Clock::time_point{};
    if (timed_) latencies_us.push_back(std::chrono::duration<double, std::micro>(now - token.stamp).count());
    const double value = work_ > 0 ? kernel(token.value, work_) : token.value;
    if (token.hops > 0) ctx.post(out_, ctx.make_payload<Token>(token.hops - 1, now, value), {});
  }
}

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
                                         spec.timed, spec.work_iterations);
    relays.push_back(relay.get());
    b.add(std::move(relay));
  }
  std::vector<ItemType> starts;
  for (std::size_t ring = 0; ring < spec.ring_count(); ++ring) {
    starts.push_back(types[spec.start(ring)]);
    b.accept_external(starts.back());
  }
  auto ws = b.build();

  const double cpu_start = process_cpu_seconds();
  const Clock::time_point start = Clock::now();
  for (std::size_t ring = 0; ring < starts.size(); ++ring) {
    ws->post(starts[ring], std::make_shared<const Token>(spec.hops, Clock::now(), 1.0 + static_cast<double>(ring)));
  }
  if (scheduling == Scheduling::free_running) {
    ws->wait_idle();
  } else {
    while (ws->run_cycle().rounds > 0) {
    }
  }
  RingResult r;
  r.seconds = seconds_since(start);
  r.cpu_seconds = process_cpu_seconds() - cpu_start;
  const WorkspaceStats stats = ws->stats();
  r.invocations = stats.invocations;
  r.delivered = stats.delivered;
  if (r.delivered != spec.expected_deliveries()) {
    std::printf("    note: %llu of %llu deliveries: tokens were evicted while waiting\n",
                static_cast<unsigned long long>(r.delivered),
                static_cast<unsigned long long>(spec.expected_deliveries()));
  }
  for (Relay* relay : relays) {
    r.latencies_us.insert(r.latencies_us.end(), relay->latencies_us.begin(), relay->latencies_us.end());
  }
  return r;
}

}  // namespace cranium::bench

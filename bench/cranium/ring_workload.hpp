#pragma once
// The benchmark's workload: P relay processors in R rings (a relay reads its own type and
// posts the next relay's), one token per ring, each token travelling a fixed number of hops.
// One token per ring, because tokens sharing a ring catch each other up and travel as one
// batch, and invocations would count batches; so R is the number of items in flight.
//
// A relay posts the next token in the workspace's payload memory (make_payload), as a
// processor that posts an item per invocation should.
// A relay either reposts the token at once (trivial: the rows that measure the engine's own
// cost) or first runs a numeric kernel for a fixed time and posts its result in the token
// (the parallel workload: what more workers should speed up).
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <string>
#include <vector>

#include <cranium/cranium.hpp>

namespace cranium::bench {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start);
double process_cpu_seconds();
double thread_cpu_seconds();  // the calling thread's
double median(std::vector<double> v);

struct Token : Payload {
  static constexpr std::string_view kTypeName = "token";
  int hops = 0;
  Clock::time_point stamp;
  double value = 0.0;  // the kernel's result so far
  Token(int h, Clock::time_point s, double v = 0.0) : hops(h), stamp(s), value(v) {}
};

// Item types made at run time: one per relay.
class RingTypes {
 public:
  explicit RingTypes(std::size_t n);
  ItemType operator[](std::size_t i) const { return &keys_[i % keys_.size()]; }

 private:
  std::deque<std::string> names_;
  std::deque<TypeKey> keys_;
};

// The numeric kernel: `iterations` dependent steps (a multiply-add and a division each), so
// its time per iteration is its latency and does not depend on what runs beside it.
double kernel(double x, std::uint64_t iterations);
// Iterations of kernel() that take about `us` microseconds on this machine (calibrated once,
// on the calling thread, from the fastest of several timed runs).
std::uint64_t kernel_iterations_for(double us);
double kernel_ns_per_iteration();

// Passes each token onward until its hops run out; optionally works on it first (kernel) and
// records hop latencies.
class Relay final : public SpecializedProcessor {
 public:
  Relay(std::string name, ItemType in, ItemType out, bool timed, std::uint64_t work = 0)
      : SpecializedProcessor(std::move(name)), in_(in), out_(out), timed_(timed), work_(work) {}
  Ports ports() const override { return {.inputs = {in_}, .queries = {}, .outputs = {out_}}; }
  void process(ProcessorContext& ctx, std::span<const ItemView> inputs) override;
  std::vector<double> latencies_us;  // touched only by process(), never on two threads at once

 private:
  ItemType in_, out_;
  bool timed_;
  std::uint64_t work_;
};

struct RingSpec {
  std::size_t processors = 1000;
  std::size_t rings = 16;  // at most one per processor: the tokens in flight
  int hops = 20000;
  bool timed = false;                 // relays record hop latencies
  std::uint64_t work_iterations = 0;  // kernel iterations per invocation; 0: trivial relays
  // Items are evicted in steady state (a run posts several times this many). It is large
  // enough that a token waiting at a relay whose worker the OS has descheduled for a few
  // milliseconds is not the oldest item yet: evicted input is not delivered, by design.
  std::size_t capacity = 100000;
  std::size_t ring_count() const { return rings < processors ? rings : processors; }
  std::size_t ring_length() const { return processors / ring_count(); }
  // the relay after relay i in its ring
  std::size_t next(std::size_t i) const {
    const std::size_t length = ring_length();
    return (i / length) * length + (i % length + 1) % length;
  }
  std::size_t start(std::size_t ring) const { return ring * ring_length(); }
  std::size_t relays() const { return ring_count() * ring_length(); }
  std::uint64_t expected_deliveries() const {
    return static_cast<std::uint64_t>(ring_count()) * static_cast<std::uint64_t>(hops + 1);
  }
};

struct RingResult {
  double seconds = 0;
  double cpu_seconds = 0;  // the process's CPU time over the run (every thread's; spinning too)
  std::uint64_t invocations = 0;
  std::uint64_t delivered = 0;
  std::vector<double> latencies_us;
  double invocations_per_s() const { return static_cast<double>(invocations) / seconds; }
};

// One run of the rings through the engine: free running waits until idle, rounds runs cycles
// until a cycle runs no round.
RingResult run_ring(const RingSpec& spec, Scheduling scheduling, Executor& executor);

}  // namespace cranium::bench

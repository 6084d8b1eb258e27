#pragma once
// Payload types and small processors shared by the CRANIUM tests.
#include <cranium/cranium.hpp>

#include <atomic>
#include <condition_variable>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace cranium::testing {

struct Ping : Payload {
  static constexpr std::string_view kTypeName = "ping";
  int n = 0;
  explicit Ping(int v = 0) : n(v) {}
  void describe(JsonWriter& out) const override { out.field("n", n); }
};

struct Pong : Payload {
  static constexpr std::string_view kTypeName = "pong";
  int n = 0;
  explicit Pong(int v = 0) : n(v) {}
  void describe(JsonWriter& out) const override { out.field("n", n); }
};

struct Composite : Payload {
  static constexpr std::string_view kTypeName = "composite";
  int sum = 0;
  explicit Composite(int s = 0) : sum(s) {}
  void describe(JsonWriter& out) const override { out.field("sum", sum); }
};

struct Mismatch : Payload {
  static constexpr std::string_view kTypeName = "mismatch_percept";
  static constexpr Signal kSignal = Signal::mismatch;
};

struct Novelty : Payload {
  static constexpr std::string_view kTypeName = "novelty_percept";
  static constexpr Signal kSignal = Signal::novelty;
};

struct Match : Payload {
  static constexpr std::string_view kTypeName = "match_percept";
  static constexpr Signal kSignal = Signal::match;
};

using ProcessFn = std::function<void(ProcessorContext&, std::span<const ItemView>)>;

// A processor whose behaviour is a function.
class FnProcessor final : public SpecializedProcessor {
 public:
  FnProcessor(std::string name, Ports ports, ProcessFn fn)
      : SpecializedProcessor(std::move(name)), ports_(std::move(ports)), fn_(std::move(fn)) {}
  Ports ports() const override { return ports_; }
  void process(ProcessorContext& ctx, std::span<const ItemView> inputs) override { fn_(ctx, inputs); }

 private:
  Ports ports_;
  ProcessFn fn_;
};

inline std::unique_ptr<SpecializedProcessor> processor(std::string name, Ports ports, ProcessFn fn) {
  return std::make_unique<FnProcessor>(std::move(name), std::move(ports), std::move(fn));
}

// "echo": a Pong(n * factor) for every Ping(n) it is handed (the workspaces' simplest relay).
inline std::unique_ptr<SpecializedProcessor> echo_pings_as_pongs(int factor = 1) {
  return processor("echo", {.inputs = {type_of<Ping>()}, .outputs = {type_of<Pong>()}},
                   [factor](ProcessorContext& ctx, std::span<const ItemView> in) {
                     for (const ItemView& v : in) ctx.post(Pong(v->as<Ping>().n * factor));
                   });
}

// A processor that records every input it is handed (not thread-safe: rounds tests only).
struct Recorder {
  std::vector<std::vector<ItemView>> calls;
  ProcessFn fn() {
    return [this](ProcessorContext&, std::span<const ItemView> in) {
      calls.emplace_back(in.begin(), in.end());
    };
  }
  std::size_t items() const {
    std::size_t n = 0;
    for (const auto& c : calls) n += c.size();
    return n;
  }
};

inline ContextIndex at(double x, double y) {
  ContextIndex index;
  index.add_referent({x, y, 0.0});
  return index;
}

inline PostOptions located(double x, double y) {
  PostOptions o;
  o.index = at(x, y);
  return o;
}

inline PostOptions with_salience(double s) {
  PostOptions o;
  o.salience = s;
  return o;
}

inline ContextCommand focus_on(double x, double y, Kernel kernel = {}) {
  ContextCommand c;
  c.target = at(x, y);
  c.kernel = kernel;
  return c;
}

// A gate that a task or processor waits at until the test opens it.
class Gate {
 public:
  void wait() {
    std::unique_lock lock(mutex_);
    entered_ = true;
    changed_.notify_all();
    changed_.wait(lock, [&] { return open_; });
  }
  void wait_until_entered() {
    std::unique_lock lock(mutex_);
    changed_.wait(lock, [&] { return entered_; });
  }
  void open() {
    std::lock_guard lock(mutex_);
    open_ = true;
    changed_.notify_all();
  }

 private:
  std::mutex mutex_;
  std::condition_variable changed_;
  bool entered_ = false;
  bool open_ = false;
};

// Item types made at run time, for workloads with many types (names must outlive the keys).
class DynamicTypes {
 public:
  explicit DynamicTypes(std::size_t n, const std::string& prefix = "t") {
    for (std::size_t i = 0; i < n; ++i) names_.push_back(prefix + std::to_string(i));
    for (std::size_t i = 0; i < n; ++i) keys_.push_back(TypeKey{names_[i], Signal::none});
  }
  ItemType operator[](std::size_t i) const { return &keys_[i]; }
  std::size_t size() const { return keys_.size(); }

 private:
  std::deque<std::string> names_;
  std::deque<TypeKey> keys_;
};

}  // namespace cranium::testing

#pragma once
// A CRANIUM workspace: a blackboard of content items with a control shell (paper 2.2, 2.5).
//
// Build, wire, validate, then run:
//
//   cranium::WorkspaceBuilder b("physical", clock, executor);
//   b.set_id(1).set_params(params).accept_external<RawBumper>();
//   b.add(std::make_unique<BumperPreprocessor>());
//   std::unique_ptr<cranium::Workspace> ws = b.build();   // throws WiringError
//
// Activation of an item at time t (all in [0, 1]):
//   a = exp(-decay_rate_per_s * age_s) * (salience_weight * s + (1 - salience_weight) * r)
// s is its salience at creation (novelty and mismatch signals start at signal_salience), r its
// relevance to the context command in force: kernel(context_distance(...)), or
// neutral_relevance when there is no command or the command says nothing about the item.
// A context command recomputes r for every item. Items below item_threshold are not handed
// to processors; a processor's activation is the highest activation among its pending input,
// and a processor below processor_threshold is not scheduled. Items expire after their ttl;
// past capacity the lowest-activation item is evicted first.
//
// Scheduling (each policy is a type of its own in src/: rounds_scheduler.cpp,
// free_running_scheduler.cpp):
//  - rounds: posts from outside wait in an inbox; run_cycle() commits them, then runs rounds
//    (every ready processor once, on the executor's worker_count() threads, the caller's
//    among them) until no processor is ready or max_rounds_per_cycle is reached. A round whose
//    expected work is small (under 20 us, from the invocations' average time) runs on the
//    caller's thread alone, as sharing it would cost more. What processors post in a round
//    is committed at the round's end in a fixed order (by processor registration order, then
//    by sequence), so the result does not depend on the executor or its worker count.
//  - free_running: outside posts are committed at once, a processor's when its invocation
//    ends (or as it reads the workspace); processors are queued as their input arrives,
//    highest activation first, and run on the executor (a ThreadPoolExecutor): at most one
//    task per worker, each taking up to 8 queued processors at a time (its share); after 64
//    invocations or 1 ms a task makes way (re-submits itself with the top queued priority) if
//    other tasks wait. More than one task runs only while invocations average 1 us or more
//    (shorter ones are mostly the commit, which tasks take in turn).
//    run_cycle() then only expires, evicts and runs the competition.
// Each run_cycle() ends with the competition: the top winners_per_cycle items (of the
// competing types) above item_threshold win and become explicit content: winner listeners
// get them and winners-policy links forward them (each item is forwarded once).
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "cranium/clock.hpp"
#include "cranium/context_index.hpp"
#include "cranium/executor.hpp"
#include "cranium/item.hpp"
#include "cranium/processor.hpp"
#include "cranium/trace.hpp"

namespace cranium {

struct WorkspaceParams {
  double item_threshold = 0.05;
  double processor_threshold = 0.05;
  double decay_rate_per_s = 0.1;
  std::size_t capacity = 10000;
  std::size_t winners_per_cycle = 3;
  TimeMs item_ttl_ms = 10000;
  double default_salience = 0.5;
  double signal_salience = 1.0;  // mismatch and novelty items
  double salience_weight = 0.5;
  double neutral_relevance = 0.5;
  int max_rounds_per_cycle = 16;
};

// A workspace parameter command (from the core layer): only the fields that are set change.
struct ParameterCommand {
  std::optional<double> item_threshold;
  std::optional<double> processor_threshold;
  std::optional<double> decay_rate_per_s;
  std::optional<std::size_t> capacity;
  std::optional<std::size_t> winners_per_cycle;
  std::optional<TimeMs> item_ttl_ms;
};

enum class Scheduling { rounds, free_running };

enum class LinkPolicy {
  every_item,  // forward each item of the linked types when it is committed
  winners,     // forward items of the linked types when they first win the competition
};

// Thrown by WorkspaceBuilder::build() and Workspace::link(): the message names the workspace,
// the offending processor and the type.
class WiringError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct WorkspaceStats {
  std::uint64_t posted = 0;              // items committed (from processors, outside and links)
  std::uint64_t invocations = 0;         // process() calls
  std::uint64_t delivered = 0;           // items handed to processors
  std::uint64_t below_threshold = 0;     // deliveries skipped: item under item_threshold
  std::uint64_t evicted = 0;             // dropped for capacity
  std::uint64_t expired = 0;             // dropped for age
  std::uint64_t wins = 0;                // item wins in the competition
  std::uint64_t forwarded = 0;           // items sent over links
  std::uint64_t context_commands = 0;
  std::uint64_t parameter_commands = 0;
  std::uint64_t processor_errors = 0;    // exceptions thrown by processors (rounds: they also
                                         // propagate out of run_cycle()); free running, also by
                                         // the observers or link targets of their posts
  std::size_t live_items = 0;
};

struct CycleReport {
  int rounds = 0;
  std::size_t committed = 0;
  std::vector<ItemView> winners;
};

class Workspace;

class WorkspaceBuilder {
 public:
  // The clock and the executor must outlive the workspace.
  WorkspaceBuilder(std::string name, const AgentClock& clock, Executor& executor);
  ~WorkspaceBuilder();

  WorkspaceBuilder& set_id(std::uint16_t id);  // the top bits of its item ids; default 0
  WorkspaceBuilder& set_params(const WorkspaceParams& params);
  WorkspaceBuilder& set_scheduling(Scheduling s);  // default: rounds
  WorkspaceBuilder& set_trace(TraceSink* sink, std::uint32_t events = kTraceAll);

  // Types posted from outside (sensor services, links from other workspaces).
  WorkspaceBuilder& accept_external(ItemType type, std::string source = "external");
  template <class T>
  WorkspaceBuilder& accept_external(std::string source = "external") {
    return accept_external(type_of<T>(), std::move(source));
  }

  // Only these types take part in the competition (default: every type).
  WorkspaceBuilder& compete_over(std::vector<ItemType> types);

  WorkspaceBuilder& add(std::unique_ptr<SpecializedProcessor> processor);

  // Validates the wiring and builds. Throws WiringError for a duplicate processor name, an
  // input or query type that no processor writes and that is not accepted from outside, or a
  // free_running workspace on an executor that cannot run tasks by itself.
  std::unique_ptr<Workspace> build();

 private:
  struct Spec;
  std::unique_ptr<Spec> spec_;
};

class Workspace {
 public:
  ~Workspace();
  Workspace(const Workspace&) = delete;
  Workspace& operator=(const Workspace&) = delete;

  const std::string& name() const;
  std::uint16_t id() const;
  Scheduling scheduling() const;

  // Posts from outside; the type must have been accepted (else WiringError).
  void post(ItemType type, std::shared_ptr<const Payload> payload, PostOptions options = {});
  template <class T>
  void post(T payload, PostOptions options = {}) {
    post(type_of<T>(), std::make_shared<const T>(std::move(payload)), std::move(options));
  }

  // Context and parameter commands. Rounds: applied at the start of the next run_cycle(), in
  // the order received. Free running: applied at once.
  void command(const ContextCommand& command);
  void command(const ParameterCommand& command);

  CycleReport run_cycle();
  // Free running: blocks until no processor is queued or running and no input is pending
  // above threshold. Rounds: returns at once.
  void wait_idle();

  // Forwards items of `types` to `target`, which must accept them from outside (else
  // WiringError). The forwarded copy has a new id in the target and the original's id as its
  // provenance. Rounds: it lands in the target's inbox. Linked workspaces may be destroyed in
  // any order: destroying the target removes the link, after the forwards already under way
  // have arrived. (Not two linked workspaces at once from two threads.)
  // `reindex`, when given, makes the forwarded copy's context index from the original (the
  // target may index content in another frame of reference); it runs under the source's lock
  // and must not call either workspace.
  using Reindex = std::function<ContextIndex(const ContentItem&)>;
  void link(Workspace& target, std::vector<ItemType> types, LinkPolicy policy, Reindex reindex = {});

  // Called at the end of every run_cycle() with that cycle's winners (possibly empty).
  void on_winners(std::function<void(std::span<const ItemView>)> listener);

  // Called with every item of `type` committed from now on (with its activation at commit),
  // on the committing thread, in commit order, after the workspace's lock is released (so it
  // may read the workspace). The type must be one this workspace can hold: output by a
  // processor or accepted from outside (else WiringError). What it throws goes to the poster
  // (the caller of post(), command() or run_cycle()); free running, for a processor's posts,
  // it is that processor's error (processor_errors; traced) and the rest carries on.
  void observe(ItemType type, std::function<void(const ItemView&)> observer);

  // Copy-out reads.
  std::vector<ItemView> items(ItemType type = nullptr) const;  // nullptr: every type
  std::optional<ItemView> find(ItemId id) const;
  double processor_activation(std::string_view processor) const;  // throws on unknown name
  std::optional<ContextCommand> context() const;
  WorkspaceParams params() const;
  WorkspaceStats stats() const;
  TimeMs now() const;

 private:
  friend class WorkspaceBuilder;
  struct Impl;
  explicit Workspace(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace cranium

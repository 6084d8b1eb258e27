#pragma once
// The workspace's implementation, shared by the workspace_*.cpp files (Workspace::Impl is a
// thin subclass of WorkspaceCore): what every scheduling policy shares. The policy itself is a
// Scheduler (scheduler.hpp) with its own queues and state. Description (fixed at build) and
// state (under `mutex`) are kept apart. Methods named *_locked expect the caller to hold the
// lock; work that must run without it (submitting tasks, forwarding over links, releasing
// items) is collected in an Effects and carried out by flush() after the lock is released, so
// that a workspace never holds its own lock while it takes another's.
#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <functional>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <utility>
#include <vector>

#include "cranium/executor.hpp"
#include "cranium/processor.hpp"
#include "cranium/workspace.hpp"
#include "activation.hpp"
#include "item_pool.hpp"
#include "item_store.hpp"
#include "scheduler.hpp"
#include "trace_writer.hpp"

namespace cranium::detail {

class WorkspaceCore;

// A post not yet committed: an outside post (in the rounds inbox, or on its way in), or a
// processor's output (committed at the end of its round, or, free running, when its
// invocation ends). The item is built by the poster, outside the workspace's lock; the commit
// gives it its id, its times and, unless the poster chose them, the workspace's salience and
// ttl. Until then no other thread can see it.
struct Submission {
  std::uint32_t type_index = 0;
  std::shared_ptr<ContentItem> item;
  std::optional<double> salience;
  std::optional<TimeMs> ttl_ms;
};

struct Forward {
  WorkspaceCore* target = nullptr;
  std::string_view producer;  // "link:<source>" (producer_name())
  ItemPtr item;
  std::optional<ContextIndex> index;  // the link's re-index of it, made under the source's lock
};

using Observer = std::function<void(const ItemView&)>;

struct Observation {
  std::shared_ptr<const Observer> observer;
  ItemView item;
};

// What to do once the lock is released.
struct Effects {
  std::vector<Task> tasks;
  std::vector<Forward> forwards;
  std::vector<Observation> observations;
  std::vector<ItemPtr> released;  // dropped items: their payloads are freed outside the lock
  bool empty() const {
    return tasks.empty() && forwards.empty() && observations.empty() && released.empty();
  }
  void clear() {
    tasks.clear();
    forwards.clear();
    observations.clear();
    released.clear();
  }
};

struct Link {
  WorkspaceCore* target = nullptr;
  std::string_view target_name;  // producer_name(): a trace line may be formatted after the target has gone
  std::string_view producer;
  LinkPolicy policy = LinkPolicy::every_item;
  Workspace::Reindex reindex;  // empty: the copy keeps the original's index
};

struct TypeInfo {
  ItemType type = nullptr;
  std::vector<std::uint32_t> consumers;       // processor slots with this type as an input
  std::optional<std::string_view> external_source; // accepted from outside, under this producer (producer_name())
  bool competes = true;
  std::vector<std::uint32_t> every_item_links;  // indexes into WorkspaceCore::links_
  std::vector<std::uint32_t> winner_links;
  std::vector<std::shared_ptr<const Observer>> observers;  // added under the lock
};

// One registered processor and what the workspace keeps about it. It is the processor's
// ProcessorContext too.
class ProcessorSlot final : public ProcessorContext {
 public:
  ProcessorSlot(WorkspaceCore& ws, std::uint32_t index, std::unique_ptr<SpecializedProcessor> p,
                Ports ports);

  // ProcessorContext
  TimeMs now() const override;
  const std::string& processor_name() const override { return processor->name(); }
  void post(ItemType type, std::shared_ptr<const Payload> payload, PostOptions options) override;
  std::vector<ItemView> items(ItemType type) const override;
  std::vector<ItemView> items_since(ItemType type, TimeMs since) const override;
  std::optional<ItemView> newest(ItemType type) const override;
  std::optional<ContextCommand> context() const override;
  PayloadPool* payload_pool() const override;
  // Throws PortViolation unless the processor declared `type` as an input or query.
  void check_query(ItemType type) const;

  WorkspaceCore& ws;
  const std::uint32_t index;  // registration order
  const std::unique_ptr<SpecializedProcessor> processor;
  const std::string_view producer;  // the processor's name as its items carry it (producer_name())
  const Ports ports;
  std::vector<std::pair<ItemType, std::uint32_t>> outputs;  // declared type -> type index

  // state, under the workspace's lock
  enum class RunState : std::uint8_t { idle, queued, running };
  RunState state = RunState::idle;   // queued: waiting to run, in its scheduler's queue
  std::vector<ItemRef> pending;      // committed input not yet handed over
  std::size_t compact_pending_at = 16;

  // touched only by the thread that runs the processor
  std::vector<ItemView> inputs;       // the current invocation's input
  std::vector<Submission> outbox;     // posts of the current round (rounds) or invocation
  std::exception_ptr error;           // what the current invocation threw
};

class WorkspaceCore {
 public:
  struct Description {
    std::string name;
    std::uint16_t id = 0;
    Scheduling scheduling = Scheduling::rounds;
    const AgentClock* clock = nullptr;
    Executor* executor = nullptr;
    TraceSink* sink = nullptr;
    std::uint32_t trace_events = kTraceAll;
    WorkspaceParams params;
    std::vector<TypeInfo> types;
    std::vector<std::pair<std::unique_ptr<SpecializedProcessor>, Ports>> processors;
  };

  explicit WorkspaceCore(Description d);
  ~WorkspaceCore();
  WorkspaceCore(const WorkspaceCore&) = delete;
  WorkspaceCore& operator=(const WorkspaceCore&) = delete;

  // --- the public API (workspace.cpp, workspace_commands.cpp, workspace_competition.cpp) ---
  const std::string& name() const { return name_; }
  std::uint16_t id() const { return id_; }
  Scheduling scheduling() const { return scheduling_; }
  void post_external(ItemType type, std::shared_ptr<const Payload> payload, PostOptions options);
  void command(const ContextCommand& command);
  void command(const ParameterCommand& command);
  CycleReport run_cycle();
  void wait_idle();
  void link(WorkspaceCore& target, const std::vector<ItemType>& types, LinkPolicy policy, Workspace::Reindex reindex);
  void on_winners(std::function<void(std::span<const ItemView>)> listener);
  void observe(ItemType type, Observer observer);
  // since: only items committed at or after it (commit order is creation order: commits read
  // the monotonic clock under the lock, so the newest-first walk stops at the first older one)
  std::vector<ItemView> items(ItemType type, bool above_threshold_only,
                              TimeMs since = std::numeric_limits<TimeMs>::min()) const;
  std::optional<ItemView> find(ItemId id) const;
  double processor_activation(std::string_view processor);
  std::optional<ContextCommand> context() const;
  WorkspaceParams params() const;
  WorkspaceStats stats() const;
  TimeMs now() const { return clock_.now(); }

  // --- for processor slots ---
  void post_from(ProcessorSlot& slot, ItemType type, std::shared_ptr<const Payload> payload,
                 PostOptions& options);
  std::optional<ItemView> newest(ItemType type) const;  // above the item threshold
  Scheduler& scheduler() { return *scheduler_; }

  // Waits for this workspace's queued and running tasks; none start after it.
  void shutdown();
  // shutdown(), after the links into this workspace are gone and their forwards arrived; and
  // the links out of it are dropped (see workspace.cpp).
  void close();
  // Links between workspaces that live apart: a workspace being destroyed first removes the
  // links into it and waits for the forwards already on their way (see ~WorkspaceCore).
  void drop_links_to(const WorkspaceCore& target);
  void forget_source(const WorkspaceCore& source);
  void forward_done();

 private:
  friend class ProcessorSlot;
  friend class RoundsScheduler;
  friend class FreeRunningScheduler;

  // posting (workspace.cpp)
  std::uint32_t type_index_of(ItemType type) const;  // UINT32_MAX when unknown
  void check_submission(ItemType type, const Payload* payload, const PostOptions& options) const;
  [[noreturn, gnu::cold]] void reject_submission(ItemType type, const Payload* payload,
                                                 const PostOptions& options) const;
  // The item of a post, built outside the lock; options are taken by reference: the context
  // index is copied once, into the item, and the provenance is moved.
  Submission prepare(std::uint32_t type_index, std::shared_ptr<const Payload>&& payload,
                     PostOptions& options, std::string_view producer) const;
  // `index`: the copy's context index when the link re-indexes (else the original's).
  void receive_forward(const ContentItem& original, std::string_view producer, const ContextIndex* index);
  void commit_locked(Submission& s, TimeMs now, Effects& fx);
  void commit_outbox_locked(ProcessorSlot& slot, TimeMs now, Effects& fx);
  void expire_locked(TimeMs now, Effects& fx) {
    if (store_.may_expire(now)) expire_some_locked(now, fx);  // mostly not: one comparison
  }
  void expire_some_locked(TimeMs now, Effects& fx);
  void evict_to_capacity_locked(TimeMs now, Effects& fx) {
    if (store_.size() > params_.capacity) evict_some_locked(now, fx);  // one item, every commit when full
  }
  void evict_some_locked(TimeMs now, Effects& fx);
  double activation_locked(const StoredItem& s, TimeMs now) const {
    return activation_at(s.base, s.created_ms, now, params_.decay_rate_per_s);
  }
  // Carries out fx (the lock released) and empties it; what a forward or an observer throws
  // goes on to the caller, and the rest of fx is dropped (every forward still marked done).
  void flush(Effects& fx);

  // commands (workspace_commands.cpp)
  void apply_locked(const ContextCommand& command, TimeMs now, Effects& fx);
  void apply_locked(const ParameterCommand& command, TimeMs now, Effects& fx);
  void rekey_locked(bool relevance_changed, bool growth_changed);
  double growth_locked(TimeMs created) {
    // a hit implies the epoch check passed for this time and rate (a change of either
    // invalidates the memo)
    if (growth_memo_valid_ && created == growth_memo_ms_) return growth_memo_;
    return new_growth_locked(created);
  }
  double new_growth_locked(TimeMs created);

  // pending input and the processors' state, shared by the schedulers (workspace_scheduling.cpp)
  // Inline, as the commit that calls them for every consumer of every item.
  void offer_locked(std::uint32_t processor, ItemRef item, double activation, Effects& fx) {
    ProcessorSlot& p = *processors_[processor];
    p.pending.push_back(item);
    if (p.pending.size() >= p.compact_pending_at) compact_pending_locked(p);
    if (activation < params_.processor_threshold) return;
    if (p.state == ProcessorSlot::RunState::idle) {
      schedule_locked(p, activation, fx);
    } else if (p.state == ProcessorSlot::RunState::queued) {
      scheduler_->input_locked(p, activation, fx);  // its priority may rise
    }
  }
  void schedule_locked(ProcessorSlot& p, double activation, Effects& fx) {
    if (closing_) return;
    p.state = ProcessorSlot::RunState::queued;
    scheduler_->queue_locked(p, activation, fx);
  }
  // input of a processor kept under threshold: forget what has gone from the workspace
  void compact_pending_locked(ProcessorSlot& p);
  void reschedule_all_locked(TimeMs now, Effects& fx);
  double pending_activation_locked(ProcessorSlot& p, TimeMs now);
  // The input of p's next invocation (p.inputs) and its activation; empty when it does not run.
  // Inline: the common case, one pending item, is a few loads and compares.
  std::optional<double> take_inputs_locked(ProcessorSlot& p, TimeMs now) {
    if (p.pending.size() != 1) return take_several_inputs_locked(p, now);
    p.inputs.clear();
    // the rules of take_several_inputs_locked() without the sort and the searches
    const StoredItem* s = store_.get(p.pending.front());
    if (s == nullptr || s->expires_ms <= now) {
      p.pending.clear();
      return std::nullopt;
    }
    const double a = activation_locked(*s, now);
    if (a < params_.processor_threshold) return std::nullopt;  // stays pending
    p.pending.clear();
    if (a < params_.item_threshold) {
      ++stats_.below_threshold;
      return std::nullopt;
    }
    p.inputs.push_back(ItemView{s->item, a});
    ++stats_.invocations;
    ++stats_.delivered;
    return a;
  }
  std::optional<double> take_several_inputs_locked(ProcessorSlot& p, TimeMs now);
  void record_error_locked(ProcessorSlot& p, std::exception_ptr error);
  // p's invocation has ended (with p.error, if it threw: recorded and cleared): idle again, and
  // queued again if input above threshold arrived meanwhile. Inline: mostly there is neither.
  void finish_locked(ProcessorSlot& p, TimeMs now, Effects& fx) {
    if (p.error) [[unlikely]] record_error_locked(p, std::exchange(p.error, nullptr));
    p.state = ProcessorSlot::RunState::idle;
    if (!p.pending.empty()) requeue_pending_locked(p, now, fx);
  }
  // input that arrived while p ran: queued again if above threshold
  void requeue_pending_locked(ProcessorSlot& p, TimeMs now, Effects& fx);

  // competition and links (workspace_competition.cpp)
  std::vector<ItemView> compete_locked(TimeMs now, Effects& fx);
  void forward_locked(std::uint32_t link, const StoredItem& s, Effects& fx);
  void trace_competition_locked(TimeMs now, std::span<const ItemView> winners);
  void add_source(WorkspaceCore& source);

  // the memory of this workspace's items; declared first, so that it is closed last, after
  // every item that the workspace itself holds has been let go (see item_pool.hpp)
  ItemPoolHandle pool_;

  // description
  const std::string name_;
  const std::uint16_t id_;
  const Scheduling scheduling_;  // reported by scheduling(); scheduler_ is the policy
  const AgentClock& clock_;
  Executor& executor_;
  std::vector<TypeInfo> types_;  // links are added under the lock; the rest is fixed
  std::unordered_map<ItemType, std::uint32_t> type_lookup_;
  std::vector<std::unique_ptr<ProcessorSlot>> processors_;
  std::unordered_map<std::string_view, std::uint32_t> processor_lookup_;

  // state
  mutable std::mutex mutex_;
  std::condition_variable idle_;
  WorkspaceParams params_;
  std::optional<ContextCommand> context_;
  ItemStore store_;
  TraceWriter trace_;
  WorkspaceStats stats_;
  std::uint64_t next_sequence_ = 1;
  TimeMs epoch_ = 0;                       // see activation.hpp
  bool growth_memo_valid_ = false;         // growth of items created at growth_memo_ms_
  TimeMs growth_memo_ms_ = 0;
  double growth_memo_ = 1.0;
  bool closing_ = false;
  bool in_cycle_ = false;
  std::size_t committed_since_cycle_ = 0;
  std::vector<Link> links_;                 // a link whose target has gone has target == nullptr
  std::vector<WorkspaceCore*> sources_;     // the workspaces with links into this one
  // forwards taken under a source's lock and not yet received here: counted up under the
  // source's lock, down under this one's
  std::atomic<std::size_t> forwards_in_flight_{0};
  std::vector<std::shared_ptr<const std::function<void(std::span<const ItemView>)>>> listeners_;
  std::vector<ItemId> last_winners_;        // sorted, to trace only changes of the winner set
  struct Candidate {
    double key;
    std::uint64_t sequence;
    std::uint32_t slot;
  };
  std::vector<Candidate> best_candidates_;  // compete_locked's, kept to reuse its storage
  struct TypeCandidates {
    std::vector<Candidate> best;  // the competition record's best k of one type
    std::size_t count = 0;
  };
  std::vector<TypeCandidates> best_by_type_;  // indexed like types_, when the record is traced
  // the policy; declared last, so that it goes first (it refers to all of the above)
  std::unique_ptr<Scheduler> scheduler_;
};

// Throws std::invalid_argument naming the workspace and the first parameter out of range.
void check_params(const WorkspaceParams& params, const std::string& workspace);
// The parameters after a parameter command: only the fields it sets change.
WorkspaceParams with_command(WorkspaceParams params, const ParameterCommand& command);
// What an exception says, for traces.
std::string describe_exception(const std::exception_ptr& error);

}  // namespace cranium::detail

namespace cranium {
// The pimpl of Workspace: everything lives in WorkspaceCore, which other files can name.
struct Workspace::Impl final : detail::WorkspaceCore {
  using WorkspaceCore::WorkspaceCore;
};
}  // namespace cranium

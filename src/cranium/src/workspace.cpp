// Workspace: the public API, posting and committing, reads, and the cycle's outline.
#include "cranium/workspace.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

#include "activation.hpp"
#include "checks.hpp"
#include "producer_names.hpp"
#include "spin_lock.hpp"
#include "workspace_core.hpp"

namespace cranium {

// --- Workspace: forwards to its core ----------------------------------------------------

Workspace::Workspace(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
// Closed before the core's destructor starts: a worker may still be about to call into the
// core (a virtual call) until its last task has ended.
Workspace::~Workspace() { impl_->close(); }

const std::string& Workspace::name() const { return impl_->name(); }
std::uint16_t Workspace::id() const { return impl_->id(); }
Scheduling Workspace::scheduling() const { return impl_->scheduling(); }
void Workspace::post(ItemType type, std::shared_ptr<const Payload> payload, PostOptions options) {
  impl_->post_external(type, std::move(payload), std::move(options));
}
void Workspace::command(const ContextCommand& command) { impl_->command(command); }
void Workspace::command(const ParameterCommand& command) { impl_->command(command); }
CycleReport Workspace::run_cycle() { return impl_->run_cycle(); }
void Workspace::wait_idle() { impl_->wait_idle(); }
void Workspace::link(Workspace& target, std::vector<ItemType> types, LinkPolicy policy, Reindex reindex) {
  impl_->link(*target.impl_, types, policy, std::move(reindex));
}
void Workspace::on_winners(std::function<void(std::span<const ItemView>)> listener) {
  impl_->on_winners(std::move(listener));
}
void Workspace::observe(ItemType type, std::function<void(const ItemView&)> observer) {
  impl_->observe(type, std::move(observer));
}
std::vector<ItemView> Workspace::items(ItemType type) const { return impl_->items(type, false); }
std::optional<ItemView> Workspace::find(ItemId id) const { return impl_->find(id); }
double Workspace::processor_activation(std::string_view processor) const {
  return impl_->processor_activation(processor);
}
std::optional<ContextCommand> Workspace::context() const { return impl_->context(); }
WorkspaceParams Workspace::params() const { return impl_->params(); }
WorkspaceStats Workspace::stats() const { return impl_->stats(); }
TimeMs Workspace::now() const { return impl_->now(); }

}  // namespace cranium

namespace cranium::detail {

namespace {

constexpr std::uint32_t kUnknownType = std::numeric_limits<std::uint32_t>::max();

bool starts_high(Signal s) { return s == Signal::mismatch || s == Signal::novelty; }

TimeMs saturating_add(TimeMs a, TimeMs b) {
  return a > std::numeric_limits<TimeMs>::max() - b ? std::numeric_limits<TimeMs>::max() : a + b;
}

}  // namespace

std::string describe_exception(const std::exception_ptr& error) {
  try {
    std::rethrow_exception(error);
  } catch (const std::exception& e) {
    return e.what();
  } catch (...) {
    return "an exception not derived from std::exception";
  }
}

// --- construction -----------------------------------------------------------------------

WorkspaceCore::WorkspaceCore(Description d)
    : name_(std::move(d.name)),
      id_(d.id),
      scheduling_(d.scheduling),
      clock_(*d.clock),
      executor_(*d.executor),
      types_(std::move(d.types)),
      params_(d.params),
      store_([&] {
        std::vector<bool> competes;
        for (const TypeInfo& t : types_) competes.push_back(t.competes);
        return competes;
      }()),
      trace_(d.sink, d.trace_events, name_, clock_) {
  store_.reserve_for_capacity(params_.capacity);
  for (std::uint32_t i = 0; i < types_.size(); ++i) type_lookup_.emplace(types_[i].type, i);
  for (auto& [processor, ports] : d.processors) {
    const auto index = static_cast<std::uint32_t>(processors_.size());
    processors_.push_back(
        std::make_unique<ProcessorSlot>(*this, index, std::move(processor), std::move(ports)));
    ProcessorSlot& slot = *processors_.back();
    for (const ItemType t : slot.ports.outputs) slot.outputs.emplace_back(t, type_index_of(t));
    processor_lookup_.emplace(slot.processor->name(), index);
  }
  // the one place that looks at the policy
  scheduler_ = scheduling_ == Scheduling::rounds ? make_rounds_scheduler(*this) : make_free_running_scheduler(*this);
}

// Linked workspaces may be destroyed in any order. A target goes after no source can reach
// it: its sources drop their links to it (no new forward starts), the forwards already taken
// arrive, then its own tasks end; and the targets it links to stop counting it as a source.
// (Destroying two linked workspaces at the same moment from two threads is not supported.)
void WorkspaceCore::close() {
  std::vector<WorkspaceCore*> sources;
  {
    std::lock_guard lock(mutex_);
    sources = std::exchange(sources_, {});
  }
  for (WorkspaceCore* source : sources) source->drop_links_to(*this);
  {
    std::unique_lock lock(mutex_);
    idle_.wait(lock, [&] { return forwards_in_flight_.load() == 0; });
  }
  shutdown();
  std::vector<WorkspaceCore*> targets;
  {
    std::lock_guard lock(mutex_);
    for (Link& l : links_) {
      if (l.target != nullptr && std::find(targets.begin(), targets.end(), l.target) == targets.end()) {
        targets.push_back(l.target);
      }
      l.target = nullptr;
    }
  }
  for (WorkspaceCore* target : targets) target->forget_source(*this);
}

WorkspaceCore::~WorkspaceCore() { close(); }  // done already by ~Workspace: a second time is a no-op

void WorkspaceCore::drop_links_to(const WorkspaceCore& target) {
  std::lock_guard lock(mutex_);
  for (Link& l : links_) {
    if (l.target == &target) l.target = nullptr;
  }
}

void WorkspaceCore::forget_source(const WorkspaceCore& source) {
  std::lock_guard lock(mutex_);
  std::erase(sources_, &source);
}

void WorkspaceCore::forward_done() {
  std::lock_guard lock(mutex_);
  if (--forwards_in_flight_ == 0) idle_.notify_all();
}  // the unlock: the destructor may run once it sees no forward in flight

void WorkspaceCore::shutdown() {
  std::unique_lock lock(mutex_);
  closing_ = true;
  scheduler_->stop_locked(lock);
}

ProcessorSlot::ProcessorSlot(WorkspaceCore& w, std::uint32_t i,
                             std::unique_ptr<SpecializedProcessor> p, Ports declared)
    : ws(w), index(i), processor(std::move(p)), producer(producer_name(processor->name())), ports(std::move(declared)) {}

// --- posting ----------------------------------------------------------------------------

std::uint32_t WorkspaceCore::type_index_of(ItemType type) const {
  const auto it = type_lookup_.find(type);
  return it == type_lookup_.end() ? kUnknownType : it->second;
}

namespace {

// What is wrong with a post, in the order the message tells it (none: nothing). Inline: every
// post asks; the message, when there is one, is built out of line.
enum class PostProblem { none, no_payload, salience, ttl, index };
inline PostProblem post_problem(const Payload* payload, const PostOptions& options) {
  if (payload == nullptr) [[unlikely]] return PostProblem::no_payload;
  if (options.salience && !(*options.salience >= 0.0 && *options.salience <= 1.0)) [[unlikely]] return PostProblem::salience;
  if (options.ttl_ms && *options.ttl_ms <= 0) [[unlikely]] return PostProblem::ttl;
  if (!is_finite(options.index)) [[unlikely]] return PostProblem::index;
  return PostProblem::none;
}

}  // namespace

inline void WorkspaceCore::check_submission(ItemType type, const Payload* payload,
                                            const PostOptions& options) const {
  if (post_problem(payload, options) != PostProblem::none) [[unlikely]] reject_submission(type, payload, options);
}

void WorkspaceCore::reject_submission(ItemType type, const Payload* payload, const PostOptions& options) const {
  std::string what;
  switch (post_problem(payload, options)) {
    case PostProblem::no_payload: what = "has no payload"; break;
    case PostProblem::salience:
      what = "has salience " + std::to_string(*options.salience) + "; expected a value in [0, 1]";
      break;
    case PostProblem::ttl: what = "has ttl " + std::to_string(*options.ttl_ms) + " ms; expected a ttl > 0"; break;
    case PostProblem::index: what = "has a context index with a NaN or infinite value"; break;
    case PostProblem::none: throw std::logic_error("reject_submission: the post has nothing wrong");
  }
  throw std::invalid_argument("workspace '" + name_ + "': a post of type '" + type_name(type) + "' " + what);
}

inline Submission WorkspaceCore::prepare(std::uint32_t type_index,
                                  std::shared_ptr<const Payload>&& payload, PostOptions& options,
                                  std::string_view producer) const {
  const ItemType type = types_[type_index].type;
  // filled in place, so that the index is copied once; id, salience and times are the commit's
  // (default-initialised, not value-initialised: the index's unused storage is not zeroed
  // only to be overwritten by the copy); in a block of this workspace's pool
  auto item = std::allocate_shared_for_overwrite<ContentItem>(ItemAllocator<ContentItem>(pool_.get()));
  item->type = type;
  item->index = options.index;
  item->signal = options.signal.value_or(type->signal);
  item->producer = producer;
  item->provenance = std::move(options.provenance);
  item->payload = std::move(payload);
  return Submission{type_index, std::move(item), options.salience, options.ttl_ms};
}

void WorkspaceCore::post_external(ItemType type, std::shared_ptr<const Payload> payload,
                                  PostOptions options) {
  const std::uint32_t t = type_index_of(type);
  if (t == kUnknownType || !types_[t].external_source) {
    throw WiringError("workspace '" + name_ + "': type '" + type_name(type) +
                      "' is not accepted from outside (declare it with accept_external)");
  }
  check_submission(type, payload.get(), options);
  scheduler_->submit(prepare(t, std::move(payload), options, *types_[t].external_source));
}

void WorkspaceCore::post_from(ProcessorSlot& slot, ItemType type,
                              std::shared_ptr<const Payload> payload, PostOptions& options) {
  std::uint32_t t = kUnknownType;
  for (const auto& [declared, index] : slot.outputs) {
    if (declared == type) t = index;
  }
  if (t == kUnknownType) {
    throw PortViolation("workspace '" + name_ + "': processor '" + slot.processor->name() +
                        "' posted type '" + type_name(type) +
                        "', which is not among its declared outputs");
  }
  check_submission(type, payload.get(), options);
  // committed when the scheduler says: rounds, at the end of the round; free running, when
  // the invocation ends (with its other posts and the hand-over of the next input)
  slot.outbox.push_back(prepare(t, std::move(payload), options, slot.producer));
  scheduler_->posted(slot);
}

void WorkspaceCore::commit_outbox_locked(ProcessorSlot& slot, TimeMs now, Effects& fx) {
  if (slot.outbox.empty()) return;
  expire_locked(now, fx);
  for (Submission& s : slot.outbox) commit_locked(s, now, fx);
  slot.outbox.clear();
}

void WorkspaceCore::receive_forward(const ContentItem& original, std::string_view producer, const ContextIndex* index) {
  PostOptions options;
  options.index = index ? *index : original.index;
  options.provenance = {original.id};
  options.salience = original.salience;
  options.signal = original.signal;
  scheduler_->submit(prepare(type_index_of(original.type), std::shared_ptr<const Payload>(original.payload),
                 options, producer));
}

void WorkspaceCore::commit_locked(Submission& submission, TimeMs now, Effects& fx) {
  const std::uint32_t type_index = submission.type_index;
  const TypeInfo& info = types_[type_index];
  ContentItem& item = *submission.item;  // not yet visible to any other thread
  item.id = (static_cast<ItemId>(id_) << 48) | next_sequence_++;
  item.salience = submission.salience.value_or(
      starts_high(item.signal) ? params_.signal_salience : params_.default_salience);
  item.created_ms = now;
  item.expires_ms = saturating_add(now, submission.ttl_ms.value_or(params_.item_ttl_ms));
  if (!item.index.time()) item.index.set_time(now);

  const ContextIndex& index = item.index;
  const double r = Relevance(context_, params_.neutral_relevance)(
      index.referents(), *index.time(), [&](Dimension d) { return index.get(d); });
  const double base = base_activation(item.salience, r, params_.salience_weight);
  const ItemRef ref = store_.insert(std::move(submission.item), type_index, base, growth_locked(now));
  ++stats_.posted;
  ++committed_since_cycle_;
  if (trace_.wants(kTracePost)) trace_.post(store_.at(ref.slot).item, base);
  for (const std::uint32_t link : info.every_item_links) forward_locked(link, store_.at(ref.slot), fx);
  for (const auto& observer : info.observers) {
    fx.observations.push_back(Observation{observer, ItemView{store_.at(ref.slot).item, base}});
  }

  evict_to_capacity_locked(now, fx);
  if (store_.get(ref) == nullptr) return;  // it was itself the lowest
  for (const std::uint32_t consumer : info.consumers) offer_locked(consumer, ref, base, fx);
}

double WorkspaceCore::new_growth_locked(TimeMs created) {
  const double decay = params_.decay_rate_per_s;
  if (decay * AgentClock::to_seconds(created - epoch_) > kMaxGrowthExponent) {
    epoch_ = created;  // move the epoch on before growth overflows
    rekey_locked(false, true);
  }
  growth_memo_valid_ = true;
  growth_memo_ms_ = created;
  growth_memo_ = growth_since(epoch_, created, decay);
  return growth_memo_;
}

void WorkspaceCore::expire_some_locked(TimeMs now, Effects& fx) {
  while (const std::optional<std::uint32_t> slot = store_.first_expired(now)) {
    if (trace_.wants(kTraceDrop)) trace_.expire(*store_.at(*slot).item);
    ++stats_.expired;
    fx.released.push_back(store_.erase(*slot));
  }
}

void WorkspaceCore::evict_some_locked(TimeMs now, Effects& fx) {
  while (store_.size() > params_.capacity) {
    const std::uint32_t slot = store_.lowest();
    const StoredItem& s = store_.at(slot);
    if (trace_.wants(kTraceDrop)) trace_.evict(*s.item, activation_locked(s, now));
    ++stats_.evicted;
    fx.released.push_back(store_.erase(slot));
  }
}

void WorkspaceCore::flush(Effects& fx) {
  // fx is empty afterwards however this ends: what a throw left undone is not done by the next
  // flush of the same Effects (a drain's, a processor's), which would submit its tasks twice
  struct Clear {
    Effects& fx;
    ~Clear() { fx.clear(); }
  } clear{fx};
  for (const Task& task : fx.tasks) executor_.submit(task);
  // Each forward is counted in its target, which waits for the count before it goes: every one
  // is marked done, also when delivering it or an earlier one throws (a target's observer may);
  // after a throw the rest are not delivered and the exception goes on to the poster.
  std::exception_ptr error;
  for (const Forward& f : fx.forwards) {
    if (!error) {
      try {
        f.target->receive_forward(*f.item, f.producer, f.index ? &*f.index : nullptr);
      } catch (...) {
        error = std::current_exception();
      }
    }
    f.target->forward_done();
  }
  if (error) std::rethrow_exception(error);
  for (const Observation& o : fx.observations) (*o.observer)(o.item);
}

// --- the cycle --------------------------------------------------------------------------

CycleReport WorkspaceCore::run_cycle() {
  // the items and payloads made on this thread in the cycle (rounds not worth sharing run
  // here) and those its flush drops (see item_pool.hpp); released when it returns
  ItemPool::Cache item_blocks(pool_.get());
  PayloadPool::Cache payload_blocks(pool_.payloads());
  CycleReport report;
  Effects fx;
  std::exception_ptr error;
  decltype(listeners_) listeners;
  {
    std::unique_lock lock(mutex_);
    if (in_cycle_) {
      throw std::logic_error("workspace '" + name_ +
                             "': run_cycle() called while another run_cycle() is running");
    }
    in_cycle_ = true;
    struct EndCycle {
      bool& flag;
      ~EndCycle() { flag = false; }  // runs with the lock held: declared after it
    } end_cycle{in_cycle_};

    const TimeMs now = clock_.now();
    scheduler_->begin_cycle_locked(now, fx);
    expire_locked(now, fx);
    report.rounds = scheduler_->run_cycle_locked(lock, fx, error);
    if (!error) {
      report.winners = compete_locked(clock_.now(), fx);
      listeners = listeners_;
    }
    report.committed = std::exchange(committed_since_cycle_, 0);
  }
  flush(fx);
  if (error) std::rethrow_exception(error);
  for (const auto& listener : listeners) (*listener)(report.winners);
  return report;
}

void WorkspaceCore::wait_idle() { scheduler_->wait_idle(); }

// --- reads ------------------------------------------------------------------------------

std::vector<ItemView> WorkspaceCore::items(ItemType type, bool above_threshold_only, TimeMs since) const {
  std::vector<ItemView> out;
  std::lock_guard lock(mutex_);
  const TimeMs now = clock_.now();
  const auto visit = [&](std::uint32_t slot) {
    const StoredItem& s = store_.at(slot);
    if (s.created_ms < since) return false;  // and so is every older one
    if (s.expires_ms <= now) return true;
    const double a = activation_locked(s, now);
    if (!above_threshold_only || a >= params_.item_threshold) out.push_back(ItemView{s.item, a});
    return true;
  };
  if (type == nullptr) {
    store_.newest_first(visit);
  } else if (const std::uint32_t t = type_index_of(type); t != kUnknownType) {
    store_.newest_first_of_type(t, visit);
  }
  return out;
}

std::optional<ItemView> WorkspaceCore::newest(ItemType type) const {
  std::optional<ItemView> out;
  const std::uint32_t t = type_index_of(type);
  if (t == kUnknownType) return out;
  std::lock_guard lock(mutex_);
  const TimeMs now = clock_.now();
  store_.newest_first_of_type(t, [&](std::uint32_t slot) {
    const StoredItem& s = store_.at(slot);
    if (s.expires_ms <= now) return true;
    const double a = activation_locked(s, now);
    if (a < params_.item_threshold) return true;
    out = ItemView{s.item, a};
    return false;
  });
  return out;
}

std::optional<ItemView> WorkspaceCore::find(ItemId id) const {
  if (workspace_of(id) != id_) return std::nullopt;
  std::lock_guard lock(mutex_);
  const std::optional<std::uint32_t> slot = store_.find(sequence_of(id));
  if (!slot) return std::nullopt;
  const StoredItem& s = store_.at(*slot);
  const TimeMs now = clock_.now();
  if (s.expires_ms <= now) return std::nullopt;
  return ItemView{s.item, activation_locked(s, now)};
}

double WorkspaceCore::processor_activation(std::string_view processor) {
  const auto it = processor_lookup_.find(processor);
  if (it == processor_lookup_.end()) {
    throw std::invalid_argument("workspace '" + name_ + "' has no processor named '" +
                                std::string(processor) + "'");
  }
  std::lock_guard lock(mutex_);
  return pending_activation_locked(*processors_[it->second], clock_.now());
}

std::optional<ContextCommand> WorkspaceCore::context() const {
  std::lock_guard lock(mutex_);
  return context_;
}

WorkspaceParams WorkspaceCore::params() const {
  std::lock_guard lock(mutex_);
  return params_;
}

WorkspaceStats WorkspaceCore::stats() const {
  std::lock_guard lock(mutex_);
  WorkspaceStats s = stats_;
  s.live_items = store_.size();
  return s;
}

// --- what a processor sees --------------------------------------------------------------

TimeMs ProcessorSlot::now() const { return ws.now(); }

void ProcessorSlot::post(ItemType type, std::shared_ptr<const Payload> payload,
                         PostOptions options) {
  ws.post_from(*this, type, std::move(payload), options);
}

void ProcessorSlot::check_query(ItemType type) const {
  const auto declared = [&](const std::vector<ItemType>& types) {
    return std::find(types.begin(), types.end(), type) != types.end();
  };
  if (type == nullptr || (!declared(ports.inputs) && !declared(ports.queries))) {
    throw PortViolation("workspace '" + ws.name() + "': processor '" + processor->name() +
                        "' queried type '" + type_name(type) +
                        "', which is not among its declared inputs or queries");
  }
  // (free running: the processor sees its own posts; the slot is never itself const: the
  // workspace owns it, only the processor's view of it is)
  ws.scheduler().reading(const_cast<ProcessorSlot&>(*this));
}

std::vector<ItemView> ProcessorSlot::items(ItemType type) const {
  check_query(type);
  return ws.items(type, true);
}

std::vector<ItemView> ProcessorSlot::items_since(ItemType type, TimeMs since) const {
  check_query(type);
  return ws.items(type, true, since);
}

std::optional<ItemView> ProcessorSlot::newest(ItemType type) const {
  check_query(type);
  return ws.newest(type);
}

std::optional<ContextCommand> ProcessorSlot::context() const { return ws.context(); }

PayloadPool* ProcessorSlot::payload_pool() const { return ws.pool_.payloads(); }

}  // namespace cranium::detail

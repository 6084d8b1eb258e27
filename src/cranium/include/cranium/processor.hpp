#pragma once
// Specialized processors: the paper's "demons". A processor declares the types it is
// triggered by (inputs), the types it may look up in the workspace (queries) and the types
// it may submit (outputs). The workspace checks the wiring when it is built and checks every
// submission and query against the declaration at run time.
//
// A processor is never run on two threads at once, so its own state needs no locking.
// Processors never create threads: the workspace's executor runs them.
#include <memory>
#include <optional>
#include <stdexcept>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "cranium/item.hpp"
#include "cranium/payload_memory.hpp"

namespace cranium {

struct Ports {
  std::vector<ItemType> inputs{};   // new items of these types trigger process()
  std::vector<ItemType> queries{};  // types the processor may read with ProcessorContext::items()
  std::vector<ItemType> outputs{};  // types it may post
};

// Thrown when a processor submits or queries a type it did not declare.
class PortViolation : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

class ProcessorContext;

class SpecializedProcessor {
 public:
  explicit SpecializedProcessor(std::string name) : name_(std::move(name)) {}
  virtual ~SpecializedProcessor() = default;
  SpecializedProcessor(const SpecializedProcessor&) = delete;
  SpecializedProcessor& operator=(const SpecializedProcessor&) = delete;

  const std::string& name() const { return name_; }
  virtual Ports ports() const = 0;

  // Called with the new items of its input types that are at or above the item threshold,
  // highest activation first (ties: oldest first). Exceptions propagate to the caller of
  // Workspace::run_cycle() (rounds) or are recorded in WorkspaceStats (free running).
  virtual void process(ProcessorContext& ctx, std::span<const ItemView> inputs) = 0;

 private:
  std::string name_;
};

// What a running processor sees of its workspace.
class ProcessorContext {
 public:
  virtual ~ProcessorContext() = default;

  virtual TimeMs now() const = 0;
  virtual const std::string& processor_name() const = 0;

  // Submits an item; the type must be one of the processor's outputs (else PortViolation).
  // Rounds: committed at the end of the round, in a fixed order; free running: when process() ends.
  virtual void post(ItemType type, std::shared_ptr<const Payload> payload, PostOptions options) = 0;

  template <class T>
  void post(T payload, PostOptions options = {}) {
    post(type_of<T>(), make_payload<T>(std::move(payload)), std::move(options));
  }

  // A payload for a post, as std::make_shared<const T>(args...) would make it, but in the
  // workspace's memory for small payloads (see cranium/payload_memory.hpp): no malloc for
  // one that fits, in steady state.
  template <class T, class... Args>
  std::shared_ptr<const T> make_payload(Args&&... args) const {
    return std::allocate_shared<const T>(PayloadAllocator<T>(payload_pool()), std::forward<Args>(args)...);
  }

  // Live items of a type (one of the processor's inputs or queries, else PortViolation), with
  // their current activations, newest first. Items under the item threshold are left out.
  virtual std::vector<ItemView> items(ItemType type) const = 0;
  template <class T>
  std::vector<ItemView> items() const { return items(type_of<T>()); }

  // The items(type) committed at or after `since` (agent time, ms), newest first (same rules),
  // without copying the older ones: for processors that look only at recent content.
  virtual std::vector<ItemView> items_since(ItemType type, TimeMs since) const {
    std::vector<ItemView> all = items(type);
    std::erase_if(all, [&](const ItemView& v) { return v->created_ms < since; });
    return all;
  }
  template <class T>
  std::vector<ItemView> items_since(TimeMs since) const { return items_since(type_of<T>(), since); }

  // The newest of items(type) (same rules: a declared input or query type, else
  // PortViolation; items under the item threshold left out), without copying the others.
  virtual std::optional<ItemView> newest(ItemType type) const {
    std::vector<ItemView> all = items(type);
    if (all.empty()) return std::nullopt;
    return std::move(all.front());
  }
  template <class T>
  std::optional<ItemView> newest() const { return newest(type_of<T>()); }

  // The context command currently in force, if any.
  virtual std::optional<ContextCommand> context() const = 0;

  // Where make_payload() allocates: the workspace's pool; none (the ordinary allocator) for
  // a context of one's own.
  virtual detail::PayloadPool* payload_pool() const { return nullptr; }
};

}  // namespace cranium

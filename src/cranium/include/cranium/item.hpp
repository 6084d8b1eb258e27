#pragma once
// Content items: the percepts, behaviors and actions that live in a workspace.
//
// CRANIUM knows nothing of what the types mean. A user type is a struct deriving from
// Payload with a static name:
//
//   struct BumperSinglePercept : cranium::Payload {
//     static constexpr std::string_view kTypeName = "bumper_single_percept";
//     int panel = 0;
//     void describe(cranium::JsonWriter& out) const override { out.field("panel", panel); }
//   };
//
// Optionally `static constexpr cranium::Signal kSignal = cranium::Signal::mismatch;` marks
// every item of the type as a match/mismatch/novelty signal (such items start highly active).
#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "cranium/clock.hpp"
#include "cranium/context_index.hpp"
#include "cranium/json_writer.hpp"

namespace cranium {

// Item ids are unique within an agent: the workspace's id (set at build) is in the top 16
// bits, a per-workspace sequence number in the rest.
using ItemId = std::uint64_t;
constexpr std::uint16_t workspace_of(ItemId id) { return static_cast<std::uint16_t>(id >> 48); }
constexpr std::uint64_t sequence_of(ItemId id) { return id & ((std::uint64_t{1} << 48) - 1); }

// Haikonen's match/mismatch/novelty signals (paper section 2.5).
enum class Signal : std::uint8_t { none, match, mismatch, novelty };
std::string_view to_string(Signal s);

struct Payload {
  virtual ~Payload() = default;
  // Writes the payload's fields into the current JSON object of a trace line.
  virtual void describe(JsonWriter& /*out*/) const {}
};

// One per C++ payload type; identity is the address (compare pointers).
struct TypeKey {
  std::string_view name;
  Signal signal = Signal::none;
};
using ItemType = const TypeKey*;

namespace detail {
template <class T>
constexpr Signal signal_of() {
  if constexpr (requires { T::kSignal; }) return T::kSignal;
  else return Signal::none;
}
}  // namespace detail

template <class T>
ItemType type_of() {
  static_assert(std::is_base_of_v<Payload, T>, "item payload types derive from cranium::Payload");
  static_assert(requires { T::kTypeName; }, "item payload types need static constexpr kTypeName");
  static const TypeKey key{T::kTypeName, detail::signal_of<T>()};
  return &key;
}

// An item as committed to a workspace. Immutable once committed; shared by reference count so
// that a processor can keep reading an item that the workspace has since evicted.
// (Fields in the order they are used: what letting an item go touches first, the index,
// whose unused room is never touched, last.)
struct ContentItem {
  std::shared_ptr<const Payload> payload;
  std::vector<ItemId> provenance;  // the items it was made from
  ItemId id = 0;
  ItemType type = nullptr;
  Signal signal = Signal::none;
  double salience = 0.0;           // activation at creation, before context and decay
  TimeMs created_ms = 0;
  TimeMs expires_ms = 0;
  std::string_view producer;       // processor, source or link name; valid for the process's life
  ContextIndex index;              // J / CJ / I / CI index; index.time() defaults to created_ms

  template <class T>
  bool is() const { return type == type_of<T>(); }

  // The payload as T; throws std::bad_cast-like std::logic_error when the type differs.
  template <class T>
  const T& as() const {
    if (!is<T>()) throw std::logic_error(std::string("item of type '") + std::string(type->name) +
                                         "' read as '" + std::string(T::kTypeName) + "'");
    return static_cast<const T&>(*payload);
  }
};

using ItemPtr = std::shared_ptr<const ContentItem>;

// An item together with its activation at the moment it was handed out.
struct ItemView {
  ItemPtr item;
  double activation = 0.0;
  const ContentItem* operator->() const { return item.get(); }
  const ContentItem& operator*() const { return *item; }
};

// What a poster gives besides the payload.
struct PostOptions {
  ContextIndex index{};
  std::vector<ItemId> provenance{};
  std::optional<double> salience{};  // default: the workspace's (signal_salience for signals)
  std::optional<Signal> signal{};    // default: the type's kSignal
  std::optional<TimeMs> ttl_ms{};    // default: the workspace's item_ttl_ms
};

}  // namespace cranium

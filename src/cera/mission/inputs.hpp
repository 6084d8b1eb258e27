#pragma once
// Picking items out of a processor's input batch. Within one workspace, item ids grow in
// commit order, so "newest" means the highest id.
#include <algorithm>
#include <optional>
#include <span>
#include <vector>

#include "cranium/item.hpp"
#include "cranium/processor.hpp"

namespace cera::mission {

// The inputs of type T, oldest first.
template <class T>
std::vector<cranium::ItemView> inputs_of(std::span<const cranium::ItemView> inputs) {
  std::vector<cranium::ItemView> out;
  for (const cranium::ItemView& v : inputs) {
    if (v->is<T>()) out.push_back(v);
  }
  std::sort(out.begin(), out.end(), [](const cranium::ItemView& a, const cranium::ItemView& b) { return a->id < b->id; });
  return out;
}

// The newest input of type T, if any.
template <class T>
std::optional<cranium::ItemView> newest_input(std::span<const cranium::ItemView> inputs) {
  std::optional<cranium::ItemView> best;
  for (const cranium::ItemView& v : inputs) {
    if (v->is<T>() && (!best || v->id > (*best)->id)) best = v;
  }
  return best;
}

// The newest live item of type T in the workspace (a query or input type of the processor).
template <class T>
std::optional<cranium::ItemView> newest_live(const cranium::ProcessorContext& ctx) {
  return ctx.newest<T>();
}

// The time an item refers to: its index's timestamp, else its creation time.
inline cranium::TimeMs item_time(const cranium::ContentItem& item) {
  return item.index.time().value_or(item.created_ms);
}

}  // namespace cera::mission

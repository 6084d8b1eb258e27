#pragma once
// "Why is this item here?": the provenance tree of an item, from the item down through every
// processor that combined its sources to the raw sensor items (posts with no "from"), read
// from the trace's post lines ("from", cranium/trace.hpp). A copy that came over a link has
// the original, in the other workspace, as its one source.
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <unordered_map>
#include <vector>

#include "tracing/item_post.hpp"
#include "tracing/trace_reader.hpp"

namespace tracing {

struct ProvenanceNode {
  std::uint64_t id = 0;
  bool found = false;       // the trace has the item's post
  bool repeated = false;    // shown already elsewhere in the tree: its sources are not repeated
  TimeMs t = 0;
  std::string workspace;
  std::string type;
  std::string by;           // the producer
  double activation = 0.0;  // at commit
  std::vector<ProvenanceNode> sources;
  std::size_t sources_left_out = 0;  // past the node limit

  bool raw() const { return found && sources.empty() && sources_left_out == 0 && !repeated; }
};

// Expands at most `max_nodes` nodes; the rest are counted in sources_left_out.
ProvenanceNode provenance(const TraceReader& trace, std::uint64_t id, std::size_t max_nodes = 1000);

// The posts of `roots` and, transitively, of their sources: each that the trace has (as
// read_post finds it). A source is posted before what it made, so one pass over the frames,
// newest first, reads them all, each frame once (sources posted later, which a trace does not
// hold, are looked for after it). nullopt as soon as more than `limit` are found.
std::optional<std::unordered_map<std::uint64_t, ItemPost>> read_sources(const TraceReader& trace,
                                                                        std::span<const std::uint64_t> roots,
                                                                        std::size_t limit);

// One line per node, indented two spaces a level:
//   <id> <type> in <workspace> by <producer>, t = <s> s, activation <a>
std::string format_provenance(const ProvenanceNode& root);

}  // namespace tracing

#pragma once
// An item's post line (cranium/trace.hpp, "ev":"post") read into its fields: what tools show of
// an item (its type, producer, activation at commit, signal, referents) and its provenance ids.
#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "tracing/trace_reader.hpp"

namespace tracing {

struct ItemPost {
  std::uint64_t id = 0;
  TimeMs t = 0;
  std::string workspace;
  std::string type;
  std::string by;                              // the producer
  double activation = 0.0;                     // at commit (0 when the trace has null)
  std::string signal;                          // "match", "mismatch", "novelty"; empty: none
  std::vector<std::uint64_t> from;             // the sources' ids
  std::vector<std::array<double, 3>> j;        // the referents
};

// nullopt when `line` is not a post line; TraceError ("the post of item ID at t = T ms: expected
// ...") when it is one but lacks a documented field.
std::optional<ItemPost> parse_post(std::string_view line);

// parse_post for a line the trace writer has just written (cranium's TraceWriter::post: every
// field once, the payload "data" last): the fields before "data" are read as parse_post reads
// them and the payload is not looked at, so a line made otherwise may be taken where parse_post
// would refuse it. A line it cannot read so goes to parse_post.
std::optional<ItemPost> parse_post_fields(std::string_view line);

namespace detail {
// parse_post through nlohmann's JSON document, field by field: what parse_post does for a line
// outside the trace writer's plain form, and the reading its own must agree with (tests).
std::optional<ItemPost> parse_post_json(std::string_view line);
}  // namespace detail

// The post of item `id` (TraceReader::find_post), parsed; TraceError names the trace file.
std::optional<ItemPost> read_post(const TraceReader& trace, std::uint64_t id);

// The posts of those of `ids` that the trace has (TraceReader::find_posts), parsed.
std::unordered_map<std::uint64_t, ItemPost> read_posts(const TraceReader& trace, std::span<const std::uint64_t> ids);

}  // namespace tracing

#pragma once
// Reads an episode's trace through its index (trace_index.hpp): a frame at a time, so that a
// question about t = 250 s of a 300 s episode decompresses a frame or two, not the file.
//
//   tracing::TraceReader trace(episode_dir);              // throws TraceError
//   trace.scan(250000, 252000, [](std::string_view line, const LineHead& h) { ...; return true; });
//   std::optional<std::string> post = trace.find_post(id);
//
// Not thread-safe (decompressed frames are cached); use one reader per thread.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <list>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <unordered_map>

#include "tracing/line_head.hpp"
#include "tracing/trace_index.hpp"

namespace tracing {

// Bad or missing trace files: a one-line message naming the file and what was expected.
class TraceError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Return false to stop.
using LineVisitor = std::function<bool(std::string_view line, const LineHead& head)>;

class TraceReader {
 public:
  // The trace of an episode folder: DIR/trace.index.json and the file it names. Throws
  // TraceError if the index is missing or malformed, or the trace file is missing or not the
  // size the index gives (a truncated file).
  explicit TraceReader(const std::filesystem::path& dir);

  const TraceIndex& index() const { return index_; }
  const std::filesystem::path& trace_path() const { return trace_path_; }

  // Frame i's lines, newline-terminated, checked against the index (TraceError if not).
  std::shared_ptr<const std::string> frame(std::size_t i) const;

  struct Position {
    std::size_t frame = 0;
    std::size_t offset = 0;  // into frame(frame)
    friend bool operator==(const Position&, const Position&) = default;
  };
  // The first line, in file order, whose time is at or after t; nullopt if none is.
  std::optional<Position> seek(TimeMs t) const;
  // fn(line, head) for each line from `from` on, in file order, until fn returns false.
  void scan_from(Position from, const LineVisitor& fn) const;
  // fn(line, head) for each line whose time is in [t0, t1], in file order.
  void scan(TimeMs t0, TimeMs t1, const LineVisitor& fn) const;
  // The post line of item `id`, if the trace has it.
  std::optional<std::string> find_post(std::uint64_t id) const;
  // The post lines of those of `ids` that the trace has (as find_post finds each), reading
  // every frame at most once: a walk over many items' provenance costs a pass over the frames
  // it touches, not a frame's decompression for each item.
  std::unordered_map<std::uint64_t, std::string> find_posts(std::span<const std::uint64_t> ids) const;

 private:
  using PostOffsets = std::unordered_map<std::uint64_t, std::size_t>;  // id -> offset in its frame
  struct Cached {
    std::shared_ptr<const std::string> text;
  };
  const Cached& cached(std::size_t i) const;
  const Cached& keep(std::size_t i, std::string text) const;  // into the cache
  // Frame i's lines, read and decompressed; touches nothing mutable (a prefetch thread calls it).
  std::string load(std::size_t i) const;
  const PostOffsets& posts_of(std::size_t i) const;

  std::filesystem::path index_path_;
  std::filesystem::path trace_path_;
  TraceIndex index_;
  mutable std::unordered_map<std::size_t, Cached> cache_;
  mutable std::list<std::size_t> recent_;  // most recently used first
  // Each frame's posts, kept once found (a few bytes a post): a provenance walk after a scan
  // (the report's) does not walk every line again.
  mutable std::vector<std::shared_ptr<const PostOffsets>> posts_;
};

// The "type" field of a post, evict, expire or forward line (the item's type); empty if none.
std::string_view item_type(std::string_view line, const LineHead& head);

}  // namespace tracing

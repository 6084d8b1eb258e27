#pragma once
// trace.index.json: where each frame of a trace file is and what it holds, so that a reader
// can go to any simulated time, or to the post of any item, without reading what comes before.
//
//   {"format":"cera-trace-index","version":1,"trace":"trace.jsonl.zst","compression":"zstd",
//    "frame_span_ms":2000,"bytes":<file size>,"raw_bytes":<decompressed size>,"lines":<count>,
//    "frames":[{"offset":0,"bytes":..,"raw_bytes":..,"first_line":0,"lines":..,
//               "t_first":..,"t_min":..,"t_max":..,"posts":{"<workspace>":[min id,max id]}},..]}
//
// A frame holds whole lines whose times fall in one span of frame_span_ms (a frame that grows
// past the writer's size limit is cut early, so two frames may share a span). With "zstd"
// each frame is one independent zstd frame (`zstdcat` reads the file whole); with "none" the
// offsets are into the plain trace.jsonl. "t_first" is the frame's first line's time; t_min
// and t_max bound all its lines' times (lines from threads that run free may come slightly
// out of time order). "posts" gives, per workspace, the smallest and largest item id posted.
#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "cranium/clock.hpp"

namespace tracing {

using cranium::TimeMs;

inline constexpr std::string_view kCompressedTraceName = "trace.jsonl.zst";
inline constexpr std::string_view kPlainTraceName = "trace.jsonl";
inline constexpr std::string_view kIndexName = "trace.index.json";

enum class Compression { none, zstd };

struct FrameInfo {
  std::uint64_t offset = 0;      // in the trace file
  std::uint64_t bytes = 0;       // in the trace file
  std::uint64_t raw_bytes = 0;   // its lines, newlines included
  std::uint64_t first_line = 0;  // the number of lines before it
  std::uint64_t lines = 0;
  TimeMs t_first = 0;
  TimeMs t_min = 0;
  TimeMs t_max = 0;
  std::map<std::string, std::pair<std::uint64_t, std::uint64_t>, std::less<>> posts;

  bool holds_post(std::uint64_t id) const;
  friend bool operator==(const FrameInfo&, const FrameInfo&) = default;
};

struct TraceIndex {
  std::string trace;                        // the trace file's name, beside the index
  Compression compression = Compression::zstd;
  TimeMs frame_span_ms = 2000;
  std::vector<FrameInfo> frames;

  std::uint64_t bytes() const { return frames.empty() ? 0 : frames.back().offset + frames.back().bytes; }
  std::uint64_t raw_bytes() const;
  std::uint64_t lines() const { return frames.empty() ? 0 : frames.back().first_line + frames.back().lines; }
  friend bool operator==(const TraceIndex&, const TraceIndex&) = default;
};

std::string to_json(const TraceIndex& index);
// Throws std::invalid_argument with "<what was expected>" (the caller names the file).
TraceIndex parse_index(std::string_view json);

}  // namespace tracing

#pragma once
// The first fields of a trace line, read without parsing the rest: every line begins
// {"t":<ms>,"ws":"<workspace>","ev":"<event>" (cranium/trace.hpp), and a post goes on with
// ,"id":<id>. Writers use it to index frames, readers to skip lines cheaply.
#include <cstdint>
#include <optional>
#include <string_view>

#include "cranium/clock.hpp"

namespace tracing {

using cranium::TimeMs;

struct LineHead {
  TimeMs t = 0;
  std::string_view ws;             // views into the line
  std::string_view ev;
  std::optional<std::uint64_t> id; // post lines only
};

// nullopt when the line does not start like a trace line.
std::optional<LineHead> read_head(std::string_view line);

}  // namespace tracing

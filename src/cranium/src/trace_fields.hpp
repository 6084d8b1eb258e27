#pragma once
// The fields that several kinds of trace line share (the format is in cranium/trace.hpp): the
// line's head, a context index, and the names of the enumerations lines give. Used by the
// workspace's own formatting (trace_writer.cpp) and by that of recorded lines, which may run on
// another thread (trace_records.cpp): both give the same bytes.
#include <cstdint>
#include <string_view>

#include "cranium/clock.hpp"
#include "cranium/context_index.hpp"
#include "cranium/json_writer.hpp"
#include "cranium/workspace.hpp"

namespace cranium::detail {

// out emptied, then {"t":t,"ws":ws,"ev":event (the object left open)
void begin_line(JsonWriter& out, TimeMs t, std::string_view ws, std::string_view event);
// "j": [[x,y,z], ...], empty without an index
void write_referents(JsonWriter& out, const ContextIndex* index);
// "j", "time" and "dims"; "time" is left out when it equals line_time (if given)
void write_index(JsonWriter& out, const ContextIndex& index, const TimeMs* line_time);

std::string_view to_string(Kernel::Shape s);
std::string_view to_string(LocationMetric m);
std::string_view to_string(LinkPolicy p);

}  // namespace cranium::detail

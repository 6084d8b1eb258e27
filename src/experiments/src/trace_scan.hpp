#pragma once
// Every line of an episode's trace, in file order, for the readers that take all of it (the
// MCAP export, the report's summary): a line that lacks a documented field becomes a
// tracing::TraceError naming the file, the line's event and its time.
#include <functional>
#include <string_view>

#include "tracing/trace_reader.hpp"

namespace experiments::detail {

// `visit` may throw nlohmann::json::exception or std::invalid_argument for a bad line.
void scan_whole_trace(const tracing::TraceReader& trace, const std::function<void(std::string_view, const tracing::LineHead&)>& visit);

}  // namespace experiments::detail

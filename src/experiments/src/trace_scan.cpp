#include "trace_scan.hpp"

#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

namespace experiments::detail {

void scan_whole_trace(const tracing::TraceReader& trace, const std::function<void(std::string_view, const tracing::LineHead&)>& visit) {
  if (trace.index().frames.empty()) return;
  trace.scan_from({0, 0}, [&](std::string_view line, const tracing::LineHead& h) {
    try {
      visit(line, h);
    } catch (const nlohmann::json::exception& e) {
      throw tracing::TraceError(trace.trace_path().string() + ": a " + std::string(h.ev) + " line at t = " + std::to_string(h.t) +
                                " ms: expected the documented fields (" + e.what() + ")");
    } catch (const std::invalid_argument& e) {
      throw tracing::TraceError(trace.trace_path().string() + ": " + e.what());
    }
    return true;
  });
}

}  // namespace experiments::detail

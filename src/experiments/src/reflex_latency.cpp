#include <algorithm>
#include <cmath>
#include <map>

#include "experiments/metrics.hpp"

namespace experiments {

LatencySummary summarize_latencies(std::vector<double> latencies_ms) {
  LatencySummary s;
  s.count = latencies_ms.size();
  if (latencies_ms.empty()) return s;
  std::sort(latencies_ms.begin(), latencies_ms.end());
  // nearest rank: the smallest value with at least p of the data at or below it
  const auto percentile = [&](double p) {
    const auto rank = static_cast<std::size_t>(std::ceil(p * static_cast<double>(latencies_ms.size())));
    return latencies_ms[std::max<std::size_t>(rank, 1) - 1];
  };
  s.p50_ms = percentile(0.50);
  s.p99_ms = percentile(0.99);
  s.max_ms = latencies_ms.back();
  return s;
}

ReflexLatencies reflex_latencies(std::span<const robots::ReflexLatency> reflexes,
                                 std::span<const TimeMs> press_times) {
  // the first application of a command answering each stimulus
  std::map<TimeMs, TimeMs> first_applied;
  for (const robots::ReflexLatency& r : reflexes) {
    const auto [it, inserted] = first_applied.emplace(r.stimulus_ms, r.applied_ms);
    if (!inserted) it->second = std::min(it->second, r.applied_ms);
  }
  ReflexLatencies out;
  for (const auto& [stimulus, applied] : first_applied) {
    if (std::binary_search(press_times.begin(), press_times.end(), stimulus)) {
      out.bump_ms.push_back(static_cast<double>(applied - stimulus));
      out.answered_press_ms.push_back(stimulus);
    } else {
      out.avoidance_ms.push_back(static_cast<double>(applied - stimulus));
    }
  }
  return out;
}

}  // namespace experiments

#pragma once
// Checking a scenario's expectations at the end of an episode, and the trace watch that the
// post expectations need (the trace is not kept in memory: the watch sees each line once).
#include <mutex>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "experiments/metrics.hpp"
#include "experiments/scenario.hpp"

namespace experiments::detail {

// The first post each post expectation looks for, from the trace lines as they are written.
// Thread-safe (workers write trace lines in free-running scheduling).
class PostWatch {
 public:
  explicit PostWatch(const std::vector<Expectation>& expectations);
  bool empty() const { return patterns_.empty(); }
  void observe(std::string_view line);
  // One per expectation given (nothing for other kinds): the time of the first matching post at
  // or after its after_s.
  std::vector<std::optional<TimeMs>> first_matches() const;

 private:
  struct Pattern {
    std::size_t expectation;
    TimeMs after_ms;
    std::string type, signal, workspace, by;
  };
  std::vector<Pattern> patterns_;
  std::size_t expectations_ = 0;
  mutable std::mutex mutex_;
  std::vector<std::optional<TimeMs>> first_;
};

// What the expectations are measured against.
struct EpisodeEvidence {
  std::string metrics_json;                      // metrics.json as it would be without them
  std::span<const CoverageSample> coverage;
  std::span<const TimeMs> press_times;           // bumper presses
  const ReflexLatencies* reflexes = nullptr;
  std::vector<std::optional<TimeMs>> first_posts;  // PostWatch::first_matches()
  TimeMs end_ms = 0;
};

std::vector<ExpectationOutcome> check_expectations(const std::vector<Expectation>& expectations,
                                                   const EpisodeEvidence& evidence);

// "2 of 5 expectations failed: <what> (<note>); ...", or "" when none failed.
std::string failure_summary(const std::vector<ExpectationOutcome>& outcomes);

}  // namespace experiments::detail

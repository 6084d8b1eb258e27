#pragma once
// The competition record (cranium/trace.hpp, "ev":"competition"): per workspace and cycle, the
// candidates of each competing type with their activations, the winners, the context's
// referents and the threshold.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "tracing/trace_reader.hpp"

namespace tracing {

struct Candidate {
  std::uint64_t id = 0;
  double activation = 0.0;
};

struct CompetingType {
  std::string type;
  std::uint64_t count = 0;          // how many items of the type competed
  std::vector<Candidate> best;      // the best of them, highest first
};

struct Competition {
  TimeMs t = 0;
  std::string workspace;
  double threshold = 0.0;
  std::vector<std::array<double, 3>> context;  // the context command's referents; empty: none
  std::vector<std::uint64_t> winners;          // rank order
  std::vector<CompetingType> candidates;       // in the workspace's type order

  bool won(std::uint64_t id) const;
  // The candidate entry of `id` and its type, if it is among the best listed.
  std::optional<std::pair<const CompetingType*, Candidate>> candidate(std::uint64_t id) const;
};

// nullopt when `line` is not a competition line; TraceError when it is one but malformed.
std::optional<Competition> parse_competition(std::string_view line);

// For each workspace, the competition nearest simulated time t (the earlier one on a tie), in
// the order the workspaces first appear in the trace. Reads the frames around t, and further
// out only for a workspace that has no record there.
std::vector<Competition> competitions_nearest(const TraceReader& trace, TimeMs t);

// An indented text block: the workspace, time, threshold and context, then one row per type
// with its candidates ("*" marks a winner), then the winners.
std::string format_competition(const Competition& c);

}  // namespace tracing

#include "tracing/provenance.hpp"

#include <cstdio>
#include <unordered_set>

#include "tracing/item_post.hpp"

namespace tracing {

namespace {

struct Builder {
  const TraceReader& trace;
  std::size_t max_nodes;
  std::size_t nodes = 0;
  std::unordered_set<std::uint64_t> seen;

  ProvenanceNode build(std::uint64_t id) {
    ProvenanceNode n;
    n.id = id;
    ++nodes;
    if (!seen.insert(id).second) {
      n.repeated = true;
      n.found = true;
      fill(n, nullptr);
      return n;
    }
    std::vector<std::uint64_t> from;
    fill(n, &from);
    for (const std::uint64_t source : from) {
      if (nodes >= max_nodes) {
        ++n.sources_left_out;
        continue;
      }
      n.sources.push_back(build(source));
    }
    return n;
  }

  // The node's fields from its post line, and its sources' ids into `from`.
  void fill(ProvenanceNode& n, std::vector<std::uint64_t>* from) {
    std::optional<ItemPost> post = read_post(trace, n.id);
    n.found = post.has_value();
    if (!post) return;
    n.t = post->t;
    n.workspace = std::move(post->workspace);
    n.type = std::move(post->type);
    n.by = std::move(post->by);
    n.activation = post->activation;
    if (from) *from = std::move(post->from);
  }
};

void format(const ProvenanceNode& n, int depth, std::string& out) {
  out.append(static_cast<std::size_t>(depth) * 2, ' ');
  out += std::to_string(n.id);
  if (!n.found) {
    out += " (not in the trace: posted before it began, or not traced)\n";
    return;
  }
  char buf[96];
  std::snprintf(buf, sizeof buf, ", t = %.3f s, activation %.4g", static_cast<double>(n.t) / 1000.0, n.activation);
  out += " " + n.type + " in " + n.workspace + " by " + n.by + buf;
  if (n.repeated) out += " (its sources are shown above)";
  else if (n.raw()) out += " (raw)";
  out += "\n";
  for (const ProvenanceNode& s : n.sources) format(s, depth + 1, out);
  if (n.sources_left_out > 0) {
    out.append(static_cast<std::size_t>(depth + 1) * 2, ' ');
    out += "... " + std::to_string(n.sources_left_out) + " more sources left out\n";
  }
}

}  // namespace

ProvenanceNode provenance(const TraceReader& trace, std::uint64_t id, std::size_t max_nodes) {
  Builder b{trace, max_nodes, 0, {}};
  return b.build(id);
}

std::string format_provenance(const ProvenanceNode& root) {
  std::string out;
  format(root, 0, out);
  return out;
}

}  // namespace tracing

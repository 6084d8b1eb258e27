#include "tracing/provenance.hpp"

#include <cstdio>
#include <unordered_set>
#include <utility>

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

std::optional<std::unordered_map<std::uint64_t, ItemPost>> read_sources(const TraceReader& trace,
                                                                        std::span<const std::uint64_t> roots,
                                                                        std::size_t limit) {
  const auto& frames = trace.index().frames;
  // the first frame whose post range holds `id` (where find_post looks first)
  const auto first_frame = [&](std::uint64_t id) {
    std::size_t i = 0;
    while (i < frames.size() && !frames[i].holds_post(id)) ++i;
    return i;
  };
  std::unordered_map<std::uint64_t, ItemPost> found;
  std::unordered_set<std::uint64_t> asked;
  std::vector<std::vector<std::uint64_t>> waiting(frames.size());
  std::vector<std::uint64_t> late;  // first looked for in a frame already read
  const auto ask = [&](std::uint64_t id, std::size_t reading) {
    if (!asked.insert(id).second) return;
    const std::size_t i = first_frame(id);
    if (i == frames.size()) return;  // not in the trace
    (i <= reading ? waiting[i] : late).push_back(id);
  };
  // the posts of `ids` into `found`, their sources asked for as found in frame `reading`
  const auto read = [&](const std::vector<std::uint64_t>& ids, std::size_t reading) {
    std::unordered_map<std::uint64_t, ItemPost> posts = read_posts(trace, ids);
    for (const std::uint64_t id : ids) {
      const auto it = posts.find(id);
      if (it == posts.end()) continue;
      for (const std::uint64_t f : it->second.from) ask(f, reading);
      found.emplace(id, std::move(it->second));
    }
    return found.size() <= limit;
  };
  if (frames.empty()) return found;
  for (const std::uint64_t id : roots) ask(id, frames.size() - 1);
  for (std::size_t i = frames.size(); i-- > 0;) {
    while (!waiting[i].empty()) {
      const std::vector<std::uint64_t> ids = std::exchange(waiting[i], {});
      if (!read(ids, i)) return std::nullopt;
    }
  }
  while (!late.empty()) {
    const std::vector<std::uint64_t> ids = std::exchange(late, {});
    if (!read(ids, frames.size() - 1)) return std::nullopt;
    for (std::vector<std::uint64_t>& w : waiting) {
      late.insert(late.end(), w.begin(), w.end());
      w.clear();
    }
  }
  return found;
}

std::string format_provenance(const ProvenanceNode& root) {
  std::string out;
  format(root, 0, out);
  return out;
}

}  // namespace tracing

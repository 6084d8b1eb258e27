#include "tracing/item_post.hpp"

#include <nlohmann/json.hpp>

namespace tracing {

std::optional<ItemPost> parse_post(std::string_view line) {
  const std::optional<LineHead> head = read_head(line);
  if (!head || head->ev != "post") return std::nullopt;
  using nlohmann::json;
  ItemPost p;
  p.t = head->t;
  p.workspace = std::string(head->ws);
  p.id = head->id.value_or(0);
  try {
    const json j = json::parse(line);
    p.id = j.at("id").get<std::uint64_t>();
    p.type = j.at("type").get<std::string>();
    p.by = j.at("by").get<std::string>();
    p.activation = j.at("activation").is_number() ? j.at("activation").get<double>() : 0.0;
    if (const auto s = j.find("signal"); s != j.end()) p.signal = s->get<std::string>();
    for (const json& f : j.at("from")) p.from.push_back(f.get<std::uint64_t>());
    for (const json& r : j.at("j")) {
      std::array<double, 3> ref{};
      for (std::size_t k = 0; k < 3 && k < r.size(); ++k) ref[k] = r.at(k).is_number() ? r.at(k).get<double>() : 0.0;
      p.j.push_back(ref);
    }
  } catch (const json::exception& e) {
    throw TraceError("the post of item " + std::to_string(p.id) + " at t = " + std::to_string(p.t) +
                     " ms: expected the documented fields (" + e.what() + ")");
  }
  return p;
}

std::optional<ItemPost> read_post(const TraceReader& trace, std::uint64_t id) {
  const std::optional<std::string> line = trace.find_post(id);
  if (!line) return std::nullopt;
  try {
    return parse_post(*line);
  } catch (const TraceError& e) {
    throw TraceError(trace.trace_path().string() + ": " + e.what());
  }
}

std::unordered_map<std::uint64_t, ItemPost> read_posts(const TraceReader& trace, std::span<const std::uint64_t> ids) {
  std::unordered_map<std::uint64_t, ItemPost> posts;
  for (auto& [id, line] : trace.find_posts(ids)) {
    try {
      if (std::optional<ItemPost> p = parse_post(line)) posts.emplace(id, std::move(*p));
    } catch (const TraceError& e) {
      throw TraceError(trace.trace_path().string() + ": " + e.what());
    }
  }
  return posts;
}

}  // namespace tracing

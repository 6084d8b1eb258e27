#include "tracing/competition.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include <nlohmann/json.hpp>

namespace tracing {

namespace {

using nlohmann::json;

std::string seconds(TimeMs t) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f", static_cast<double>(t) / 1000.0);
  return buf;
}

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

}  // namespace

bool Competition::won(std::uint64_t id) const { return std::find(winners.begin(), winners.end(), id) != winners.end(); }

std::optional<std::pair<const CompetingType*, Candidate>> Competition::candidate(std::uint64_t id) const {
  for (const CompetingType& t : candidates) {
    for (const Candidate& c : t.best) {
      if (c.id == id) return std::pair(&t, c);
    }
  }
  return std::nullopt;
}

std::optional<Competition> parse_competition(std::string_view line) {
  const std::optional<LineHead> head = read_head(line);
  if (!head || head->ev != "competition") return std::nullopt;
  Competition c;
  c.t = head->t;
  c.workspace = std::string(head->ws);
  try {
    const json j = json::parse(line);
    c.threshold = j.at("threshold").get<double>();
    for (const json& r : j.at("j")) c.context.push_back({r.at(0).get<double>(), r.at(1).get<double>(), r.at(2).get<double>()});
    for (const json& w : j.at("winners")) c.winners.push_back(w.get<std::uint64_t>());
    for (const auto& [type, entry] : j.at("candidates").items()) {
      CompetingType t;
      t.type = type;
      t.count = entry.at("n").get<std::uint64_t>();
      for (const json& b : entry.at("best")) t.best.push_back({b.at(0).get<std::uint64_t>(), b.at(1).get<double>()});
      c.candidates.push_back(std::move(t));
    }
  } catch (const json::exception& e) {
    throw TraceError("a competition line at t = " + std::to_string(c.t) + " ms: expected the documented fields (" +
                     e.what() + ")");
  }
  return c;
}

std::vector<Competition> competitions_nearest(const TraceReader& trace, TimeMs t) {
  const TraceIndex& index = trace.index();
  std::vector<std::string> order;               // workspaces with records, as first seen
  std::map<std::string, Competition> nearest;
  const auto closer = [&](const Competition& a, const Competition& b) {
    const TimeMs da = std::llabs(a.t - t), db = std::llabs(b.t - t);
    return da < db || (da == db && a.t < b.t);
  };
  // widen the window around t until every workspace that has records has one in it
  TimeMs half = index.frame_span_ms;
  TimeMs last_t = index.frames.empty() ? 0 : index.frames.back().t_max;
  TimeMs first_t = index.frames.empty() ? 0 : index.frames.front().t_min;
  for (;;) {
    trace.scan(t - half, t + half, [&](std::string_view line, const LineHead& h) {
      if (h.ev != "competition") return true;
      std::optional<Competition> c = parse_competition(line);
      auto it = nearest.find(c->workspace);
      if (it == nearest.end()) {
        order.push_back(c->workspace);
        nearest.emplace(c->workspace, std::move(*c));
      } else if (closer(*c, it->second)) {
        it->second = std::move(*c);
      }
      return true;
    });
    const bool whole_trace = t - half <= first_t && t + half >= last_t;
    if (!nearest.empty() || whole_trace) break;
    half *= 4;
  }
  std::vector<Competition> out;
  for (const std::string& ws : order) out.push_back(std::move(nearest.at(ws)));
  return out;
}

std::string format_competition(const Competition& c) {
  std::string s = c.workspace + " at t = " + seconds(c.t) + " s: threshold " + number(c.threshold) + ", context ";
  if (c.context.empty()) {
    s += "none";
  } else {
    for (std::size_t i = 0; i < c.context.size(); ++i) {
      s += (i ? " " : "") + std::string("(") + number(c.context[i][0]) + ", " + number(c.context[i][1]) + ")";
    }
  }
  s += "\n";
  std::size_t width = 4;
  for (const CompetingType& t : c.candidates) width = std::max(width, t.type.size());
  for (const CompetingType& t : c.candidates) {
    s += "  " + t.type + std::string(width - t.type.size(), ' ') + "  " + std::to_string(t.count) + " competing:";
    for (const Candidate& k : t.best) s += " " + std::to_string(k.id) + " " + number(k.activation) + (c.won(k.id) ? "*" : "");
    s += "\n";
  }
  s += "  winners:";
  if (c.winners.empty()) s += " none";
  for (const std::uint64_t w : c.winners) {
    const auto entry = c.candidate(w);
    s += " " + std::to_string(w);
    if (entry) s += " (" + entry->first->type + ", " + number(entry->second.activation) + ")";
  }
  s += "\n";
  return s;
}

}  // namespace tracing

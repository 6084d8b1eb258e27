#include "report_data.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <fstream>
#include <future>
#include <map>
#include <optional>
#include <span>
#include <sstream>
#include <stdexcept>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include <tinyxml2.h>

#include "sweep_records.hpp"
#include "trace_scan.hpp"
#include "tracing/competition.hpp"
#include "tracing/item_post.hpp"
#include "tracing/provenance.hpp"
#include "tracing/trace_reader.hpp"

namespace experiments::detail {

namespace {

using nlohmann::json;
using tracing::LineHead;
using tracing::TimeMs;

constexpr TimeMs kPeriodMs = 100;
constexpr const char* kExplicitContent = "mission";  // the workspace whose winners reach the core layer
constexpr int kLocalBits = 48;                       // cranium: the workspace id is above these
constexpr std::uint64_t kLocalMask = (std::uint64_t{1} << kLocalBits) - 1;
constexpr std::uint64_t kExactInJavaScript = std::uint64_t{1} << 53;

double rounded(double v, double per_unit) { return std::round(v * per_unit) / per_unit; }


std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return {};
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// A string field's value in a line, found by its key (the first occurrence: the documented
// fields come before any payload); empty if absent.
// `pattern` is the key as the line has it: "\"by\":\"". memmem, not string_view::find: most
// lines lack "signal", and find stops at every quote of a long line to compare.
std::string_view string_field(std::string_view line, std::string_view pattern) {
  const void* hit = memmem(line.data(), line.size(), pattern.data(), pattern.size());
  if (!hit) return {};
  const std::size_t at = static_cast<std::size_t>(static_cast<const char*>(hit) - line.data());
  const std::size_t begin = at + pattern.size();
  const std::size_t end = line.find('"', begin);
  return end == std::string_view::npos ? std::string_view() : line.substr(begin, end - begin);
}

class Strings {
 public:
  int of(std::string_view s) {
    const auto it = index_.find(s);  // no string made to look one up
    if (it != index_.end()) return it->second;
    list_.emplace_back(s);
    return index_[list_.back()] = static_cast<int>(list_.size() - 1);
  }
  json to_json() const { return list_; }

 private:
  struct Hash {
    using is_transparent = void;
    std::size_t operator()(std::string_view s) const { return std::hash<std::string_view>{}(s); }
  };
  std::vector<std::string> list_;
  std::unordered_map<std::string, int, Hash, std::equal_to<>> index_;
};

// An item's post as the provenance walk takes it, viewing the text where it is kept (the
// post store's or a post read from the trace): no copies of names and sources per item.
struct WalkedPost {
  std::uint64_t id = 0;
  TimeMs t = 0;
  double activation = 0.0;
  std::string_view workspace, type, by, signal;
  std::span<const std::uint64_t> from;
  std::optional<std::pair<double, double>> j;  // the first referent's x and y

  static WalkedPost of(const tracing::ItemPost& p) {
    WalkedPost w{p.id, p.t, p.activation, p.workspace, p.type, p.by, p.signal, p.from, std::nullopt};
    if (!p.j.empty()) w.j.emplace(p.j[0][0], p.j[0][1]);
    return w;
  }
};

// Every item's post as the trace has it (what TraceReader::find_posts and parse_post give for
// its id: the first line carrying the id, if that is its post), kept as the lines go by, for the
// report's provenance walk without reading the trace again: the episode's own summary.
class PostStore {
 public:
  void line(std::string_view text, const LineHead& h) {
    if (!h.id) return;
    std::uint32_t& slot = slot_of(*h.id);
    if (slot != kNone) return;  // the first line with the id is the one find_posts finds
    slot = static_cast<std::uint32_t>(posts_.size());
    Stored& stored = posts_.emplace_back();
    if (h.ev != "post") return;
    const std::optional<tracing::ItemPost> p = tracing::parse_post_fields(text);  // the writer's own line
    if (!p) return;
    stored.post = true;
    stored.t = p->t;
    stored.activation = p->activation;
    stored.workspace = string_of(p->workspace);
    stored.type = string_of(p->type);
    stored.by = string_of(p->by);
    stored.signal = string_of(p->signal);
    stored.from_begin = from_.size();
    stored.from_count = p->from.size();
    from_.insert(from_.end(), p->from.begin(), p->from.end());
    if (!p->j.empty()) {
      stored.has_j = true;
      stored.jx = p->j[0][0];
      stored.jy = p->j[0][1];
    }
  }

  // The post as parse_post reads it, but of its referents only the first's x and y (all the
  // report takes of them); valid while the store is.
  std::optional<WalkedPost> find(std::uint64_t id) const {
    const std::uint32_t slot = find_slot(id);
    if (slot == kNone || !posts_[slot].post) return std::nullopt;
    const Stored& s = posts_[slot];
    WalkedPost p{id, s.t, s.activation, strings_[s.workspace], strings_[s.type], strings_[s.by], strings_[s.signal],
                 std::span(from_).subspan(s.from_begin, s.from_count), std::nullopt};
    if (s.has_j) p.j.emplace(s.jx, s.jy);
    return p;
  }

 private:
  static constexpr std::uint32_t kNone = 0xffffffffu;
  static constexpr std::uint64_t kMaxDense = std::uint64_t{1} << 26;  // local ids further up: hashed
  struct Stored {
    TimeMs t = 0;
    double activation = 0.0, jx = 0.0, jy = 0.0;
    std::size_t from_begin = 0;
    std::uint32_t from_count = 0;
    std::uint16_t workspace = 0, type = 0, by = 0, signal = 0;
    bool post = false, has_j = false;
  };

  // Items' local ids count up from 1 in each workspace: a slot per local id.
  std::uint32_t& slot_of(std::uint64_t id) {
    const std::uint64_t base = id & ~kLocalMask, local = id & kLocalMask;
    if (local >= kMaxDense) return sparse_.try_emplace(id, kNone).first->second;
    std::vector<std::uint32_t>& dense = dense_[base];
    if (dense.size() <= local) dense.resize(std::max<std::size_t>(local + 1, dense.size() * 2), kNone);
    return dense[local];
  }
  std::uint32_t find_slot(std::uint64_t id) const {
    const std::uint64_t base = id & ~kLocalMask, local = id & kLocalMask;
    if (local >= kMaxDense) {
      const auto it = sparse_.find(id);
      return it == sparse_.end() ? kNone : it->second;
    }
    const auto it = dense_.find(base);
    return it == dense_.end() || it->second.size() <= local ? kNone : it->second[local];
  }
  std::uint16_t string_of(const std::string& s) {
    const auto it = string_index_.find(s);
    if (it != string_index_.end()) return it->second;
    if (strings_.size() > 0xffff) throw std::runtime_error("the report's post store: too many distinct names");
    strings_.push_back(s);
    return string_index_[s] = static_cast<std::uint16_t>(strings_.size() - 1);
  }

  std::vector<Stored> posts_;
  std::vector<std::uint64_t> from_;
  std::vector<std::string> strings_;
  std::unordered_map<std::string, std::uint16_t> string_index_;
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> dense_;
  std::unordered_map<std::uint64_t, std::uint32_t> sparse_;
};

// The line kept for each tick: the nearest (or the latest at or before it), as text until the end.
struct Kept {
  TimeMs t = 0;
  std::string line;
  bool set = false;
  std::shared_ptr<tracing::Competition> parsed;  // a competition's line, read once no later line can take its tick
};

// The summary, from the trace's lines in file order (line()), then finish() once the last is in:
// the posts of the provenance walk come from `trace` (read again) or, when the lines were kept
// as they went by, from `store`.
class Extractor {
 public:
  Extractor(const tracing::TraceReader* trace, const PostStore* store) : trace_(trace), store_(store), eager_(store != nullptr) {}

  void line(std::string_view text, const LineHead& h) {
    if (h.id) workspace_base(h.ws, *h.id);
    if (h.ev == "post") return post(text, h);
    if (h.ev == "competition") return competition(text, h);
    if (h.ws == "core") return core(text, h);
    if (h.ev == "context") return context(text, h);
    if (h.ev == "params") return params(text, h);
    if (h.ws == "episode" && h.ev == "map") return map(text, h);
  }

  // `end_ms`: the latest line's time.
  json finish(TimeMs end_ms) {
    end_ms_ = end_ms;
    ticks_ = static_cast<std::size_t>(end_ms / kPeriodMs) + 1;
    poses_.resize(ticks_);  // ticks past the end are not shown
    for (auto& [ws, kept] : competitions_) kept.resize(ticks_);
    json out;
    out["end_ms"] = end_ms_;
    out["period_ms"] = kPeriodMs;
    out["ticks"] = ticks_;
    out["pose"] = pose_series();
    out["state_names"] = state_names_;
    for (json& s : state_) s.get_ref<json::array_t&>().resize(state_names_.size() + 1);  // names seen later
    out["state"] = std::move(state_);
    out["attention"] = std::move(attention_);
    out["params"] = std::move(params_);
    out["context"] = std::move(context_);
    for (const auto& [id, open] : open_simple_) behaviors_.push_back({open.first, end_ms_, "simple", open.second, "running"});
    for (const auto& [id, open] : open_mission_) behaviors_.push_back({open.first, end_ms_, "mission", open.second, "running"});
    out["behaviors"] = std::move(behaviors_);
    out["bumps"] = std::move(bumps_);
    out["reflexes"] = std::move(reflexes_);
    out["signals"] = {{"mismatch", signal_counts("mismatch")}, {"novelty", signal_counts("novelty")}};
    out["maps"] = std::move(maps_);
    std::vector<std::uint64_t> winners;
    std::unordered_set<std::uint64_t> explicit_winners;
    out["competitions"] = competition_series(winners, explicit_winners);
    out["explicit_content"] = kExplicitContent;
    bool complete = true;
    out["items"] = items(winners, explicit_winners, complete);
    out["items_complete"] = complete;
    out["kinds"] = std::move(kinds_);
    json bases = json::object();
    for (const auto& [ws, base] : bases_) bases[ws] = base;
    out["workspaces"] = std::move(bases);
    out["strings"] = strings_.to_json();
    return out;
  }

 private:
  static json parse(std::string_view text, const LineHead& h) {
    json j = json::parse(text, nullptr, false);
    if (j.is_discarded()) throw std::invalid_argument("a " + std::string(h.ev) + " line at t = " + std::to_string(h.t) + " ms: expected JSON");
    return j;
  }

  void workspace_base(std::string_view ws, std::uint64_t id) {
    if (bases_.find(ws) == bases_.end()) bases_.emplace(std::string(ws), id & ~kLocalMask);
  }

  std::size_t tick_at_or_after(TimeMs t) const {
    return static_cast<std::size_t>(std::max<TimeMs>(0, (t + kPeriodMs - 1) / kPeriodMs));
  }

  void post(std::string_view text, const LineHead& h) {
    const std::string_view type = tracing::item_type(text, h);
    const std::string_view by = string_field(text, R"("by":")");
    if (by.starts_with("link:")) return;  // a copy: the original tells it
    if (const std::string_view signal = string_field(text, R"("signal":")"); signal == "mismatch" || signal == "novelty") {
      std::vector<int>& counts = signals_[std::string(signal)];
      const auto second = static_cast<std::size_t>(std::max<TimeMs>(0, h.t / 1000));
      if (counts.size() <= second) counts.resize(second + 1, 0);
      ++counts[second];
    }
    if (type == "body_state") {
      const std::size_t k = tick_at_or_after(h.t);
      if (poses_.size() <= k) poses_.resize(k + 1);  // the end is known at finish()
      if (!poses_[k].set || h.t >= poses_[k].t) poses_[k] = {h.t, std::string(text), true, nullptr};
    } else if (type == "raw_bumper_contact") {
      const json d = parse(text, h).at("data");
      if (d.at("pressed").get<bool>()) bumps_.push_back({h.t, d.at("panel")});
    } else if (type == "simple_behavior" && h.ws == "physical") {
      const json d = parse(text, h).at("data");
      const std::string priority = d.at("priority").get<std::string>();
      if (priority != "mission") reflexes_.push_back({h.t, d.at("kind"), priority});
    } else if (type == "behavior_status" && h.ws == "physical") {
      const json d = parse(text, h).at("data");
      behavior_change(open_simple_, "simple", d.at("behavior").get<std::uint64_t>(), d.at("kind").get<std::string>(),
                      d.at("outcome").get<std::string>(), h.t);
    } else if (type == "mission_behavior") {
      const json d = parse(text, h).at("data");
      mission_labels_[*h.id] = d.at("kind").get<std::string>() + (d.value("from_attention", false) ? " (attention)" : " (novelty)");
    } else if (type == "mission_status") {
      const json d = parse(text, h).at("data");
      const std::uint64_t behavior = d.at("mission_behavior").get<std::uint64_t>();
      const auto label = mission_labels_.find(behavior);
      behavior_change(open_mission_, "mission", behavior, label == mission_labels_.end() ? "mission behavior" : label->second,
                      d.at("outcome").get<std::string>(), h.t);
    }
  }

  // A behavior's band opens when it starts and closes at its first other outcome.
  void behavior_change(std::map<std::uint64_t, std::pair<TimeMs, std::string>>& open, const char* layer,
                       std::uint64_t behavior, const std::string& label, const std::string& outcome, TimeMs t) {
    const auto it = open.find(behavior);
    if (outcome == "started") {
      if (it == open.end()) open.emplace(behavior, std::pair(t, label));
      return;
    }
    if (it == open.end()) return;
    behaviors_.push_back({it->second.first, t, layer, it->second.second, outcome});
    open.erase(it);
  }

  void competition(std::string_view text, const LineHead& h) {
    std::vector<Kept>& kept = competitions_[std::string(h.ws)];
    const TimeMs below = h.t / kPeriodMs;
    for (TimeMs k = below; k <= below + 1; ++k) {
      if (k < 0) continue;
      const TimeMs d = std::llabs(h.t - k * kPeriodMs);
      if (d * 2 > kPeriodMs) continue;
      if (kept.size() <= static_cast<std::size_t>(k)) kept.resize(static_cast<std::size_t>(k) + 1);  // cut at finish()
      Kept& slot = kept[static_cast<std::size_t>(k)];
      const TimeMs ds = std::llabs(slot.t - k * kPeriodMs);
      if (!slot.set || d < ds || (d == ds && h.t < slot.t)) slot = {h.t, std::string(text), true, nullptr};
    }
    if (eager_) read_final(h.ws, kept, h.t);
  }

  // As the lines go by (the episode's own summary), a tick's competition is read as soon as no
  // later line can take the tick: a workspace's competitions come in time order, so none after
  // one at `t` is nearer a tick more than half a period before t. (Out of order, the summary
  // gives up: the report reads the trace instead.)
  void read_final(std::string_view ws, std::vector<Kept>& kept, TimeMs t) {
    auto [at, added] = read_upto_.try_emplace(std::string(ws), std::pair<TimeMs, std::size_t>(t, 0));
    auto& [last_t, upto] = at->second;
    if (!added && t < last_t) throw std::logic_error("competitions out of time order");
    last_t = t;
    for (; upto < kept.size() && static_cast<TimeMs>(upto) * kPeriodMs + kPeriodMs / 2 < t; ++upto) {
      Kept& k = kept[upto];
      if (!k.set || k.parsed) continue;
      std::optional<tracing::Competition> c = tracing::parse_competition(k.line);
      if (!c) continue;  // finish() takes it as before
      k.parsed = std::make_shared<tracing::Competition>(std::move(*c));
      std::string().swap(k.line);
    }
  }

  void core(std::string_view text, const LineHead& h) {
    const json j = parse(text, h);
    if (const auto s = j.find("state"); s != j.end() && s->is_object()) {
      json row = json::array({h.t});
      row.get_ref<json::array_t&>().resize(state_names_.size() + 1);
      for (const auto& [name, value] : s->items()) {
        auto at = std::find(state_names_.begin(), state_names_.end(), name);
        if (at == state_names_.end()) {
          state_names_.push_back(name);
          row.push_back(nullptr);
          at = state_names_.end() - 1;
        }
        row[static_cast<std::size_t>(at - state_names_.begin()) + 1] = value.is_number() ? json(rounded(value.get<double>(), 1000)) : json();
      }
      state_.push_back(std::move(row));
    }
    if (h.ev != "attention") return;
    const json& target = j.at("target");
    attention_.push_back({h.t, rounded(target.at(0).get<double>(), 100), rounded(target.at(1).get<double>(), 100),
                          strings_.of(j.value("reason", "")), nullptr, nullptr});
    pending_kernel_ = attention_.size() - 1;
  }

  // The mission workspace's context command after an attention line gives its kernel.
  void context(std::string_view text, const LineHead& h) {
    context_.push_back({h.t, h.ws});
    if (h.ws != "mission" || !pending_kernel_) return;
    const json j = parse(text, h);
    json& a = attention_[*pending_kernel_];
    a[4] = j.value("kernel", "");
    a[5] = j.value("scale", json());
    pending_kernel_.reset();
  }

  void params(std::string_view text, const LineHead& h) {
    json j = parse(text, h);
    for (const char* key : {"t", "ws", "ev"}) j.erase(key);
    params_.push_back({h.t, h.ws, std::move(j)});
  }

  void map(std::string_view text, const LineHead& h) {
    const json j = parse(text, h);
    maps_.push_back({h.t, j.at("origin").at(0), j.at("origin").at(1), j.at("resolution"), j.at("width"), j.at("height"),
                     j.at("cells")});
  }

  json pose_series() const {
    json out = json::array();
    std::array<double, 3> last{0.0, 0.0, 0.0};
    std::optional<std::size_t> first;
    for (std::size_t k = 0; k < poses_.size() && !first; ++k) first = poses_[k].set ? std::optional(k) : std::nullopt;
    if (first) last = pose_of(poses_[*first]);  // before the first body state: where it was then
    for (const Kept& p : poses_) {
      if (p.set) last = pose_of(p);
      out.push_back(rounded(last[0], 100));
      out.push_back(rounded(last[1], 100));
      out.push_back(rounded(last[2], 100));
    }
    return out;
  }

  static std::array<double, 3> pose_of(const Kept& k) {
    const json j = json::parse(k.line);
    const json& pose = j.at("data").at("pose");
    return {pose.at(0).get<double>(), pose.at(1).get<double>(), pose.at(2).get<double>()};
  }

  json signal_counts(const std::string& signal) const {
    const auto it = signals_.find(signal);
    std::vector<int> counts = it == signals_.end() ? std::vector<int>() : it->second;
    counts.resize(static_cast<std::size_t>(end_ms_ / 1000) + 1, 0);
    return counts;
  }

  // An id as the page reads it inside a record of workspace `base`.
  json compact(std::uint64_t id, std::uint64_t base) const {
    if ((id & ~kLocalMask) == base && base != 0) return id & kLocalMask;
    if (id >= kExactInJavaScript) throw std::runtime_error("item id " + std::to_string(id) + ": too large for the report's JavaScript numbers");
    return std::to_string(id);
  }

  std::uint64_t base_of(std::string_view ws) const {
    const auto it = bases_.find(ws);
    return it == bases_.end() ? 0 : it->second;
  }

  json competition_series(std::vector<std::uint64_t>& winners, std::unordered_set<std::uint64_t>& explicit_winners) {
    json out = json::object();
    for (auto& [ws, kept] : competitions_) {
      const bool explicit_content = ws == kExplicitContent;
      const std::uint64_t base = base_of(ws);
      json records = json::array();
      for (Kept& k : kept) {
        if (!k.set) {
          records.push_back(nullptr);
          continue;
        }
        const tracing::Competition c = k.parsed ? std::move(*k.parsed) : *tracing::parse_competition(k.line);
        json w = json::array();
        for (const std::uint64_t id : c.winners) {
          w.push_back(compact(id, base));
          winners.push_back(id);
          if (explicit_content) explicit_winners.insert(id);
        }
        json types = json::array();
        for (const tracing::CompetingType& t : c.candidates) {
          json best = json::array();
          for (const tracing::Candidate& b : t.best) {
            best.push_back(compact(b.id, base));
            best.push_back(significant4(b.activation));
          }
          types.push_back({strings_.of(t.type), t.count, std::move(best)});
        }
        json context = json::array();
        for (const auto& r : c.context) context.push_back({rounded(r[0], 100), rounded(r[1], 100)});
        records.push_back({c.t, c.threshold, std::move(w), std::move(types), std::move(context)});
        k.line.clear();
        k.line.shrink_to_fit();
      }
      out[ws] = std::move(records);
    }
    return out;
  }

  // The posts the walk below reads, read a generation at a time (the roots, their sources, the
  // sources' sources, ...), each generation in one pass over the frames it touches. The walk
  // takes generations in the same order (breadth first), so every post it reads before it stops
  // at kMaxReportItems is in a generation read here: the generations are read until as many
  // posts are found, or none is left.
  std::unordered_map<std::uint64_t, tracing::ItemPost> prefetch(const std::deque<std::uint64_t>& roots) const {
    std::unordered_map<std::uint64_t, tracing::ItemPost> posts;
    std::unordered_set<std::uint64_t> asked(roots.begin(), roots.end());
    std::vector<std::uint64_t> generation(roots.begin(), roots.end());
    while (!generation.empty() && posts.size() < kMaxReportItems) {
      std::unordered_map<std::uint64_t, tracing::ItemPost> found = tracing::read_posts(*trace_, generation);
      std::vector<std::uint64_t> next;
      for (const std::uint64_t id : generation) {
        const auto it = found.find(id);
        if (it == found.end()) continue;
        for (const std::uint64_t f : it->second.from) {
          if (asked.insert(f).second) next.push_back(f);
        }
      }
      posts.merge(found);
      generation.swap(next);
    }
    return posts;
  }

  // The winners' posts and, transitively, their sources' (provenance.hpp's walk, every branch),
  // column by column per workspace in id order (report_data.hpp); the explicit content's
  // winners also with their signal and referent.
  json items(const std::vector<std::uint64_t>& roots, const std::unordered_set<std::uint64_t>& explicit_winners, bool& complete) {
    std::map<std::string_view, std::vector<WalkedPost>> by_workspace;  // each in id order below
    std::unordered_set<std::uint64_t> seen;
    std::deque<std::uint64_t> queue;
    for (const std::uint64_t id : roots) {
      if (seen.insert(id).second) queue.push_back(id);
    }
    // every post of the walk kept as the lines went by, or read in one pass over the trace, or
    // (too many) a generation at a time
    std::unordered_map<std::uint64_t, tracing::ItemPost> posts;
    if (!store_) {
      const std::vector<std::uint64_t> root_ids(queue.begin(), queue.end());
      std::optional<std::unordered_map<std::uint64_t, tracing::ItemPost>> all = tracing::read_sources(*trace_, root_ids, kMaxReportItems);
      posts = all ? std::move(*all) : prefetch(queue);
    }
    const auto post_of = [&](std::uint64_t id) -> std::optional<WalkedPost> {
      if (store_) return store_->find(id);
      const auto found = posts.find(id);
      if (found == posts.end()) return std::nullopt;
      return WalkedPost::of(found->second);  // posts stays as it is until the end
    };
    std::size_t stored = 0;
    while (!queue.empty()) {
      const std::uint64_t id = queue.front();
      queue.pop_front();
      if (stored >= kMaxReportItems) {
        complete = false;
        break;
      }
      const std::optional<WalkedPost> p = post_of(id);
      if (!p) continue;  // the page says so, as `cera trace --why` does
      for (const std::uint64_t f : p->from) {
        if (seen.insert(f).second) queue.push_back(f);
      }
      if (!bases_.contains(p->workspace)) bases_.emplace(p->workspace, id & ~kLocalMask);
      by_workspace[p->workspace].push_back(*p);  // each id once (seen)
      ++stored;
    }
    for (auto& [ws, posts] : by_workspace) {
      std::sort(posts.begin(), posts.end(), [](const WalkedPost& a, const WalkedPost& b) { return a.id < b.id; });
    }
    json out = json::object();
    std::map<std::pair<int, int>, int> kinds;
    for (auto& [ws, posts] : by_workspace) {
      json ids = json::array(), times = json::array(), kind = json::array(), activation = json::array(), counts = json::array(),
           from = json::array(), content = json::object();
      std::uint64_t last_id = base_of(ws);
      TimeMs last_t = 0;
      for (const WalkedPost& p : posts) {
        const std::uint64_t id = p.id;
        ids.push_back(id - last_id);
        times.push_back(p.t - last_t);
        last_id = id;
        last_t = p.t;
        const std::pair<int, int> k{strings_.of(p.type), strings_.of(p.by)};
        const auto [at, added] = kinds.emplace(k, static_cast<int>(kinds.size()));
        if (added) kinds_.push_back({k.first, k.second});
        kind.push_back(at->second);
        activation.push_back(significant4(p.activation));
        counts.push_back(p.from.size());
        for (const std::uint64_t f : p.from) {
          // an older item of the same workspace as its distance below this one, else its full id
          if ((f & ~kLocalMask) == (id & ~kLocalMask) && f < id) {
            from.push_back(id - f);
          } else {
            if (f >= kExactInJavaScript) throw std::runtime_error("item id " + std::to_string(f) + ": too large for the report's JavaScript numbers");
            from.push_back(std::to_string(f));
          }
        }
        if (explicit_winners.contains(id)) {
          json j = !p.j ? json() : json::array({rounded(p.j->first, 100), rounded(p.j->second, 100)});
          content[std::to_string(id & kLocalMask)] = {p.signal.empty() ? json() : json(strings_.of(p.signal)), std::move(j)};
        }
      }
      out[std::string(ws)] = {{"id", std::move(ids)}, {"t", std::move(times)}, {"kind", std::move(kind)}, {"activation", std::move(activation)},
                 {"sources", std::move(counts)}, {"from", std::move(from)}, {"content", std::move(content)}};
    }
    return out;
  }

  const tracing::TraceReader* trace_;
  const PostStore* store_;
  bool eager_;  // competitions read as they become final (read_final)
  std::map<std::string, std::pair<TimeMs, std::size_t>, std::less<>> read_upto_;  // per workspace: latest competition time, ticks read below
  TimeMs end_ms_ = 0;
  std::size_t ticks_ = 0;
  Strings strings_;
  std::map<std::string, std::uint64_t, std::less<>> bases_;
  std::vector<Kept> poses_;
  std::map<std::string, std::vector<Kept>> competitions_;
  json kinds_ = json::array();  // [type, producer] string indexes, by kind index
  std::vector<std::string> state_names_;
  json state_ = json::array();
  json attention_ = json::array();
  std::optional<std::size_t> pending_kernel_;
  json params_ = json::array();
  json context_ = json::array();
  json behaviors_ = json::array();
  std::map<std::uint64_t, std::pair<TimeMs, std::string>> open_simple_, open_mission_;
  std::unordered_map<std::uint64_t, std::string> mission_labels_;
  json bumps_ = json::array();
  json reflexes_ = json::array();
  std::map<std::string, std::vector<int>> signals_;
  json maps_ = json::array();
};

// Any of the trace's files: with one there, the others must be too (TraceReader says which is not).
bool has_trace_files(const std::filesystem::path& dir) {
  for (const char* name : {"trace.index.json", "trace.jsonl.zst", "trace.jsonl"}) {
    if (std::filesystem::exists(dir / name)) return true;
  }
  return false;
}

// The extractor's summary up to `end`; its errors name the trace file.
json finish_summary(Extractor& extractor, TimeMs end, const std::filesystem::path& trace_file) {
  try {
    return extractor.finish(end);
  } catch (const json::exception& e) {
    throw tracing::TraceError(trace_file.string() + ": expected the documented fields (" + e.what() + ")");
  } catch (const tracing::TraceError& e) {
    throw tracing::TraceError(trace_file.string() + ": " + e.what());
  }
}

// Throws TraceError when the trace is missing (the scenario traced it), truncated or has no index.
json trace_summary(const std::filesystem::path& dir) {
  const tracing::TraceReader trace(dir);
  TimeMs end = 0;
  for (const tracing::FrameInfo& f : trace.index().frames) end = std::max(end, f.t_max);
  Extractor extractor(&trace, nullptr);
  scan_whole_trace(trace, [&](std::string_view line, const LineHead& h) { extractor.line(line, h); });
  return finish_summary(extractor, end, trace.trace_path());
}

// 10^k for k = 0..22: every one exact in a double.
constexpr double kPowersOfTen[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
                                   1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
constexpr int kMaxExactPower = 22;

}  // namespace

double significant4_by_text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return std::strtod(buf, nullptr);
}

// printf rounds the exact binary value to 4 significant digits (ties to even) and strtod takes
// the double nearest that decimal. Here |v| is scaled by an exact power of ten into [1000, 10000)
// with one rounding (an error below 1e-12 there), so its rounding to a whole m is printf's unless
// the scaled value lies within 1e-6 of a half (then the text decides); m and the power are exact,
// so one division or multiplication gives the nearest double, as strtod does.
double significant4(double v) {
  const double a = std::fabs(v);
  if (!(a > 0.0) || !std::isfinite(a)) return significant4_by_text(v);  // zeros, NaN, infinities
  int e = static_cast<int>(std::floor(std::log10(a)));                 // 10^e <= a < 10^(e+1), or one off
  for (int attempt = 0; attempt < 2; ++attempt) {
    const int shift = 3 - e;
    if (shift > kMaxExactPower || -shift > kMaxExactPower) break;
    const double scaled = shift >= 0 ? a * kPowersOfTen[shift] : a / kPowersOfTen[-shift];
    if (scaled < 1000.0 || scaled >= 10000.0) {
      e += scaled < 1000.0 ? -1 : 1;
      continue;
    }
    const double whole = std::floor(scaled);
    const double fraction = scaled - whole;
    if (std::fabs(fraction - 0.5) < 1e-6) break;
    const double m = fraction > 0.5 ? whole + 1.0 : whole;
    const double r = shift >= 0 ? m / kPowersOfTen[shift] : m * kPowersOfTen[-shift];
    return v < 0.0 ? -r : r;
  }
  return significant4_by_text(v);
}

struct EpisodeSummary::Impl {
  std::filesystem::path trace_file;
  PostStore store;
  Extractor extractor{nullptr, &store};
  TimeMs end = 0;  // the latest line's time (the index's latest frame's t_max)
  bool ok = true;
  std::future<json> finishing;  // finish_in_background()'s
};

EpisodeSummary::EpisodeSummary(std::filesystem::path trace_file) : impl_(std::make_unique<Impl>()) {
  impl_->trace_file = std::move(trace_file);
}
EpisodeSummary::~EpisodeSummary() = default;

void EpisodeSummary::frame(const std::string& lines) noexcept {
  Impl& s = *impl_;
  if (!s.ok) return;
  try {
    std::size_t offset = 0;
    while (offset < lines.size()) {
      const std::size_t end = lines.find('\n', offset);
      const std::string_view line(lines.data() + offset, (end == std::string::npos ? lines.size() : end) - offset);
      const std::optional<LineHead> h = tracing::read_head(line);
      if (!h) throw std::invalid_argument("a line without its head");
      s.end = std::max(s.end, h->t);
      s.extractor.line(line, *h);
      s.store.line(line, *h);
      if (end == std::string::npos) break;
      offset = end + 1;
    }
  } catch (...) {  // the trace reader's turn: it names the line
    s.ok = false;
  }
}

bool EpisodeSummary::ok() const { return impl_->ok; }

json EpisodeSummary::finish() {
  if (impl_->finishing.valid()) return impl_->finishing.get();  // its exceptions as finish_summary's
  return finish_summary(impl_->extractor, impl_->end, impl_->trace_file);
}

void EpisodeSummary::finish_in_background() {
  if (impl_->finishing.valid()) return;
  Impl& s = *impl_;
  s.finishing = std::async(std::launch::async, [&s] { return finish_summary(s.extractor, s.end, s.trace_file); });
}

namespace {

json coverage_rows(const std::filesystem::path& file) {
  json rows = json::array();
  for (const CoveragePoint& p : read_coverage(file)) rows.push_back({p.time_s, rounded(p.coverage, 10000)});
  return rows;
}

void flatten(const tinyxml2::XMLElement& e, const std::string& path, json& rows) {
  const std::string name = e.Name();
  const bool list = name == "events" || name == "expectations";
  for (const tinyxml2::XMLElement* c = e.FirstChildElement(); c; c = c->NextSiblingElement()) {
    const std::string child = path.empty() ? c->Name() : path + "." + c->Name();
    if (list) {
      std::string attributes;
      for (const tinyxml2::XMLAttribute* a = c->FirstAttribute(); a; a = a->Next()) {
        attributes += (attributes.empty() ? "" : " ") + std::string(a->Name()) + "=" + a->Value();
      }
      rows.push_back({child, attributes});
      continue;
    }
    for (const tinyxml2::XMLAttribute* a = c->FirstAttribute(); a; a = a->Next()) rows.push_back({child + "." + a->Name(), a->Value()});
    flatten(*c, child, rows);
  }
}

}  // namespace

json scenario_rows(const std::filesystem::path& scenario_xml) {
  json rows = json::array();
  const std::string text = read_text(scenario_xml);
  if (text.empty()) return rows;
  tinyxml2::XMLDocument doc;
  if (doc.Parse(text.data(), text.size()) != tinyxml2::XML_SUCCESS || !doc.RootElement()) {
    throw std::invalid_argument(scenario_xml.string() + ":" + std::to_string(doc.ErrorLineNum()) + ": expected the scenario's XML");
  }
  const tinyxml2::XMLElement& root = *doc.RootElement();
  for (const tinyxml2::XMLAttribute* a = root.FirstAttribute(); a; a = a->Next()) rows.push_back({std::string("scenario.") + a->Name(), a->Value()});
  flatten(root, "", rows);
  return rows;
}

json episode_report_data(const std::filesystem::path& dir, const std::string& metrics, EpisodeSummary* summary) {
  json data;
  data["format"] = "cera-episode-report";
  data["version"] = 1;
  data["title"] = std::filesystem::absolute(dir).lexically_normal().filename().string();
  if (data["title"].get<std::string>().empty()) data["title"] = std::filesystem::absolute(dir).lexically_normal().parent_path().filename().string();
  data["metrics"] = json::parse(metrics, nullptr, false);
  if (data["metrics"].is_discarded() || !data["metrics"].is_object()) {
    throw std::invalid_argument((dir / "metrics.json").string() + ": expected the JSON object `cera run` writes");
  }
  data["scenario"] = scenario_rows(dir / "scenario.xml");
  double fps = 30.0;
  for (const json& row : data["scenario"]) {
    if (row[0] == "video.fps") fps = std::strtod(row[1].get<std::string>().c_str(), nullptr);
  }
  data["fps"] = fps > 0 ? fps : 30.0;
  data["video"] = std::filesystem::exists(dir / "video.mp4") ? json("video.mp4") : json();
  data["coverage"] = coverage_rows(dir / "coverage.csv");
  std::string level;
  for (const json& row : data["scenario"]) {
    if (row[0] == "trace.level") level = row[1].get<std::string>();
  }
  // level none writes an empty trace: nothing to show; without scenario.xml, what is there
  const bool traced = level.empty() ? has_trace_files(dir) : level != "none";
  if (!traced) {
    data["trace"] = json();
  } else if (summary && summary->ok()) {
    data["trace"] = summary->finish();
  } else {
    data["trace"] = trace_summary(dir);
  }
  return data;
}

}  // namespace experiments::detail

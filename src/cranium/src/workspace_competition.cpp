// The competition for explicit content, winner listeners and links between workspaces.
#include <algorithm>
#include <limits>
#include <stdexcept>
#include <utility>

#include "activation.hpp"
#include "checks.hpp"
#include "producer_names.hpp"
#include "workspace_core.hpp"

namespace cranium::detail {

namespace {
// The competition record lists each type's best two, more only to reach every winner of the
// type: the best winners_per_cycle of every type made the record a sixth of the compressed
// trace (the activations, new digits every cycle, are most of its compressed bytes).
constexpr std::size_t kListedPerType = 2;
}  // namespace

std::vector<ItemView> WorkspaceCore::compete_locked(TimeMs now, Effects& fx) {
  std::vector<ItemView> winners;
  std::vector<std::uint32_t> winner_slots;
  const std::size_t k = params_.winners_per_cycle;
  const bool record = trace_.wants(kTraceCompetition);
  std::vector<TypeCandidates>& by_type = best_by_type_;  // kept to reuse its storage
  if (record) {
    by_type.resize(types_.size());
    for (TypeCandidates& t : by_type) {
      t.best.clear();
      t.count = 0;
    }
  }
  if (k > 0 && store_.size() > 0) {
    // the order of keys is the order of activations, so no activation is computed here; the
    // store keeps the best competing items as they come and go
    std::vector<Candidate>& best = best_candidates_;
    best.clear();
    if (!record) {
      store_.best(k, [&](std::uint32_t slot) {
        const StoredItem& s = store_.at(slot);
        best.push_back(Candidate{s.key, s.sequence, slot});
      });
    } else {
      // the competition record: the best of each competing type, and how many there were
      // (the store keeps both as items come and go)
      const auto before = [](const Candidate& a, const Candidate& b) {
        return a.key > b.key || (a.key == b.key && a.sequence < b.sequence);
      };
      const auto keep_best = [&](std::vector<Candidate>& list, std::size_t n, const Candidate& c) {
        if (list.size() == n && !before(c, list.back())) return;
        if (list.size() == n) list.pop_back();
        list.insert(std::upper_bound(list.begin(), list.end(), c, before), c);
      };
      const std::size_t per_type = std::max(k, kListedPerType);
      for (std::uint32_t type = 0; type < types_.size(); ++type) {
        if (!types_[type].competes) continue;
        TypeCandidates& t = by_type[type];
        store_.best_of_type(type, per_type, [&](std::uint32_t slot) {
          const StoredItem& s = store_.at(slot);
          t.best.push_back(Candidate{s.key, s.sequence, slot});
        });
        t.count = store_.live_of_type(type);
      }
      // the best k overall are among the best per_type >= k of each type
      for (const TypeCandidates& t : by_type) {
        for (const Candidate& c : t.best) keep_best(best, k, c);
      }
    }
    for (const Candidate& c : best) {
      const StoredItem& s = store_.at(c.slot);
      const double a = activation_locked(s, now);
      if (a < params_.item_threshold) break;  // the rest are lower still
      winners.push_back(ItemView{s.item, a});
      winner_slots.push_back(c.slot);
    }
  }

  stats_.wins += winners.size();
  for (const std::uint32_t slot : winner_slots) {
    StoredItem& s = store_.at(slot);
    if (s.won) continue;
    s.won = true;  // winners-policy links forward an item the first time it wins
    for (const std::uint32_t link : types_[s.type_index].winner_links) forward_locked(link, s, fx);
  }

  if (record) trace_competition_locked(now, winners);

  std::vector<ItemId> ids;
  for (const ItemView& w : winners) ids.push_back(w->id);
  std::sort(ids.begin(), ids.end());
  if (ids != last_winners_) {
    if (trace_.wants(kTraceWin)) trace_.win(winners);
    last_winners_ = std::move(ids);
  }
  return winners;
}

void WorkspaceCore::trace_competition_locked(TimeMs now, std::span<const ItemView> winners) {
  std::vector<CompetingType> types;
  std::vector<std::pair<ItemId, double>> best;  // every type's, one after another
  std::vector<std::size_t> listed(best_by_type_.size(), 0);
  for (std::uint32_t t = 0; t < best_by_type_.size(); ++t) {
    const TypeCandidates& c = best_by_type_[t];
    const auto won = std::count_if(winners.begin(), winners.end(), [&](const ItemView& w) { return w->type == types_[t].type; });
    listed[t] = std::min(c.best.size(), std::max(kListedPerType, static_cast<std::size_t>(won)));
    for (std::size_t i = 0; i < listed[t]; ++i) {
      const StoredItem& s = store_.at(c.best[i].slot);
      best.emplace_back(s.item->id, activation_locked(s, now));
    }
  }
  std::size_t first = 0;
  for (std::uint32_t t = 0; t < best_by_type_.size(); ++t) {
    if (best_by_type_[t].count == 0) continue;
    types.push_back({types_[t].type->name, best_by_type_[t].count, std::span(best).subspan(first, listed[t])});
    first += listed[t];
  }
  trace_.competition(params_.item_threshold, context_, winners, types);
}

void WorkspaceCore::forward_locked(std::uint32_t link, const StoredItem& s, Effects& fx) {
  const Link& l = links_[link];
  if (l.target == nullptr) return;  // the target has been destroyed
  std::optional<ContextIndex> index;
  if (l.reindex) index = l.reindex(*s.item);  // first: if it throws, nothing is counted
  ++l.target->forwards_in_flight_;  // before this lock is released: the target waits for it
  ++stats_.forwarded;
  if (trace_.wants(kTraceForward)) trace_.forward(*s.item, l.target_name, l.policy);
  fx.forwards.push_back(Forward{l.target, l.producer, s.item, std::move(index)});
}

void WorkspaceCore::link(WorkspaceCore& target, const std::vector<ItemType>& types,
                         LinkPolicy policy, Workspace::Reindex reindex) {
  const std::string what = "workspace '" + name_ + "': cannot link to workspace '" + target.name_ + "'";
  if (&target == this) throw WiringError(what + ": a workspace cannot link to itself");
  if (types.empty()) throw WiringError(what + " without any type");
  std::vector<std::uint32_t> source_types;
  for (const ItemType t : types) {
    const std::string type = type_name(t);
    const std::uint32_t in_target = target.type_index_of(t);
    if (in_target == std::numeric_limits<std::uint32_t>::max() ||
        !target.types_[in_target].external_source) {
      throw WiringError(what + ": it does not accept type '" + type +
                        "' from outside (declare it there with accept_external)");
    }
    const std::uint32_t here = type_index_of(t);
    if (here == std::numeric_limits<std::uint32_t>::max()) {
      throw WiringError(what + ": type '" + type + "' can never be in '" + name_ +
                        "' (no processor outputs it and it is not accepted from outside)");
    }
    source_types.push_back(here);
  }
  const std::string_view producer = producer_name("link:" + name_);
  target.add_source(*this);
  std::lock_guard lock(mutex_);
  const auto index = static_cast<std::uint32_t>(links_.size());
  links_.push_back(Link{&target, producer_name(target.name_), producer, policy, std::move(reindex)});
  for (const std::uint32_t t : source_types) {
    auto& links = policy == LinkPolicy::every_item ? types_[t].every_item_links
                                                   : types_[t].winner_links;
    if (std::find(links.begin(), links.end(), index) == links.end()) links.push_back(index);
  }
}

void WorkspaceCore::add_source(WorkspaceCore& source) {
  std::lock_guard lock(mutex_);
  if (std::find(sources_.begin(), sources_.end(), &source) == sources_.end()) sources_.push_back(&source);
}

void WorkspaceCore::on_winners(std::function<void(std::span<const ItemView>)> listener) {
  if (!listener) throw std::invalid_argument("workspace '" + name_ + "': on_winners needs a listener");
  std::lock_guard lock(mutex_);
  listeners_.push_back(std::make_shared<const std::function<void(std::span<const ItemView>)>>(
      std::move(listener)));
}

}  // namespace cranium::detail

namespace cranium::detail {

void WorkspaceCore::observe(ItemType type, Observer observer) {
  if (!observer) throw std::invalid_argument("workspace '" + name_ + "': observe needs an observer");
  const std::uint32_t t = type_index_of(type);
  if (t == std::numeric_limits<std::uint32_t>::max()) {
    throw WiringError("workspace '" + name_ + "': cannot observe type '" + type_name(type) +
                      "': no processor outputs it and it is not accepted from outside");
  }
  std::lock_guard lock(mutex_);
  types_[t].observers.push_back(std::make_shared<const Observer>(std::move(observer)));
}

}  // namespace cranium::detail

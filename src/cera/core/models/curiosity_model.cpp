// curiosity: the paper's rule-based emotional model (section 3.2, figure 14). Rules read the
// explicit content that reaches the core layer and keep their own state; together they give the
// next contextual J-index. Meta-goal: keep a positive emotional state (satisfy curiosity, avoid
// what caused fear, escape boredom).
//  - curiosity: a novelty percept's CJ-index pulls attention towards it, the more the larger the
//    unexplored region behind it and the nearer it is;
//  - fear: bumps (and, a little, mismatches) raise fear; while afraid, places near recent impacts repel
//    attention and the physical workspace is made more vigilant (a lower item threshold); a
//    place where a goal failed is dreaded: no novelty near it is attended for dread_s;
//  - boredom: time spent around the same places; the more bored, the more already-visited
//    targets are discounted and the less the current focus is held on to.
#include <algorithm>
#include <cmath>
#include <map>

#include "cera/cognitive_model.hpp"
#include "cera/percepts.hpp"

namespace cera::curiosity_model {
namespace {

struct Candidate {
  OdometryPoint target;
  double path_distance = 0.0;
  int unknown_cells = 0;
  cranium::TimeMs seen_ms = 0;
};

class CuriosityModel final : public CognitiveModel {
 public:
  explicit CuriosityModel(ModelContext& ctx)
      : curiosity_gain_(ctx.params.get("curiosity_gain", 1.0)),
        fear_gain_(ctx.params.get("fear_gain", 1.5)),
        boredom_gain_(ctx.params.get("boredom_gain", 1.0)),
        distance_scale_(ctx.params.get("distance_scale_m", 3.0)),
        persistence_(ctx.params.get("persistence", 0.35)),
        fear_decay_s_(ctx.params.get("fear_decay_s", 8.0)),
        reached_m_(ctx.params.get("reached_m", 0.7)),
        vigilant_threshold_(ctx.params.get("vigilant_item_threshold", 0.02)),
        calm_threshold_(ctx.params.get("calm_item_threshold", 0.05)),
        memory_ms_(cranium::AgentClock::from_seconds(ctx.params.get("novelty_memory_s", 3.0))),
        dread_ms_(cranium::AgentClock::from_seconds(ctx.params.get("dread_s", 40.0))),
        dread_radius_(ctx.params.get("dread_radius_m", 1.0)) {
    if (distance_scale_ <= 0 || fear_decay_s_ <= 0 || reached_m_ <= 0 || memory_ms_ <= 0 || dread_ms_ < 0 ||
        dread_radius_ < 0)
      throw std::invalid_argument(
          "curiosity model: distance_scale_m, fear_decay_s, reached_m and novelty_memory_s must be > 0, dread_s "
          "and dread_radius_m >= 0");
  }

  CoreCommands step(const CoreInput& in) override {
    const double dt = last_ms_ < 0 ? 0.0 : cranium::AgentClock::to_seconds(in.now_ms - last_ms_);
    last_ms_ = in.now_ms;
    CoreCommands out;

    feel(in, dt);
    learn_from_goal_reports(in);
    remember_novelty(in);
    if (focus_ && (in.pose.position() - *focus_).norm() < reached_m_) focus_.reset();  // curiosity satisfied

    // The rules vote on every remembered novelty; the best one becomes the focus of attention.
    const Candidate* best = nullptr;
    double best_score = -std::numeric_limits<double>::infinity();
    for (const Candidate& c : candidates_) {
      const double s = score(c, in.pose.position());
      if (s > best_score) {
        best_score = s;
        best = &c;
      }
    }
    curiosity_ = best ? std::clamp(best_score, 0.0, 1.0) : curiosity_ * 0.9;
    if (best && (!focus_ || (best->target - *focus_).norm() > 0.5)) {
      focus_ = best->target;
      Attention a;
      a.target = best->target;
      a.reason = fear_ > 0.5 ? "curiosity_despite_fear" : (boredom_ > 0.5 ? "boredom" : "curiosity");
      out.attention = a;
    }

    // Fear makes the physical layer vigilant: weaker percepts are processed too.
    const bool afraid = fear_ > 0.5;
    if (afraid != vigilant_) {
      vigilant_ = afraid;
      cranium::ParameterCommand p;
      p.item_threshold = afraid ? vigilant_threshold_ : calm_threshold_;
      out.physical = p;
    }
    return out;
  }

  std::vector<std::pair<std::string, double>> state() const override {
    return {{"curiosity", curiosity_}, {"fear", fear_}, {"boredom", boredom_}};
  }

 private:
  // Emotional state from the explicit content: bumps and mismatches are frightening; lingering
  // in the same place is boring.
  void feel(const CoreInput& in, double dt) {
    fear_ *= std::exp(-dt / fear_decay_s_);
    // item ids grow with time: anything above the highest id seen so far is news
    cranium::ItemId newest = newest_seen_;
    for (const cranium::ItemView& v : in.explicit_content) {
      if (v->id <= newest_seen_) continue;
      newest = std::max(newest, v->id);
      if (v->is<BumperComplexPercept>()) {
        fear_ = std::min(1.0, fear_ + 0.6);
        if (v->index.primary()) impacts_.push_back(referent_in<OdometryFrame>(v->index));  // CoreInput's frame
      } else if (v->is<MismatchPercept>()) {
        // a surprise startles a little; sonar mismatches are common, so it must take many
        // to frighten (else fear is always saturated and means nothing)
        fear_ = std::min(1.0, fear_ + 0.01);
      }
    }
    newest_seen_ = newest;
    if (impacts_.size() > 20) impacts_.erase(impacts_.begin());

    // visits: seconds spent per 1 m cell, slowly forgotten
    const Cell here = cell_of(in.pose.position());
    for (auto& [cell, seconds] : visits_) seconds *= std::exp(-dt / 120.0);
    visits_[here] += dt;
    boredom_ = std::clamp(visits_[here] / 30.0, 0.0, 1.0);
  }

  void remember_novelty(const CoreInput& in) {
    for (const cranium::ItemView& v : in.explicit_content) {
      if (!v->is<NoveltyPercept>()) continue;
      const NoveltyPercept& n = v->as<NoveltyPercept>();
      candidates_.push_back({n.target, n.path_distance_m, n.unknown_cells, in.now_ms});
    }
    std::erase_if(failures_, [&](const Failure& f) { return in.now_ms - f.at_ms > dread_ms_; });
    // dread: a place where a goal failed is not tried again for a while (Yamauchi's blacklist,
    // felt as an emotion: the model keeps it, not the map)
    std::erase_if(candidates_, [&](const Candidate& c) {
      const bool dreaded = std::any_of(failures_.begin(), failures_.end(),
                                       [&](const Failure& f) { return (f.target - c.target).norm() < dread_radius_; });
      return dreaded || in.now_ms - c.seen_ms > memory_ms_ || (in.pose.position() - c.target).norm() < reached_m_;
    });
  }

  // A mission behavior that failed tells where not to look again for a while.
  void learn_from_goal_reports(const CoreInput& in) {
    for (const cranium::ItemView& v : in.goal_reports) {
      if (!v->is<MissionStatus>()) continue;
      const MissionStatus& s = v->as<MissionStatus>();
      if (s.outcome != BehaviorOutcome::failed) continue;
      impacts_.push_back(s.target);  // treated like a place that hurt: fear repels attention from it
      failures_.push_back({s.target, in.now_ms});
      fear_ = std::min(1.0, fear_ + 0.3);
      if (focus_ && (*focus_ - s.target).norm() < 1.0) focus_.reset();
    }
  }

  double score(const Candidate& c, const Vec2& robot) const {
    const double gain = std::sqrt(static_cast<double>(std::max(c.unknown_cells, 1))) / 10.0;
    double s = curiosity_gain_ * gain / (1.0 + c.path_distance / distance_scale_);
    // boredom discounts places already visited
    const auto v = visits_.find(cell_of(c.target));
    const double visited = v == visits_.end() ? 0.0 : std::min(1.0, v->second / 10.0);
    s -= boredom_gain_ * (0.3 + boredom_) * visited * 0.2;
    // fear repels attention from recent impacts
    for (const OdometryPoint& p : impacts_) {
      const double d = (c.target - p).norm();
      s -= fear_gain_ * (0.2 + fear_) * std::exp(-d * d / 2.0) * 0.2;
    }
    // attention is sticky, less so when bored
    if (focus_ && (c.target - *focus_).norm() < 1.0) s += persistence_ * (1.0 - 0.5 * boredom_) * 0.2;
    (void)robot;
    return s;
  }

  struct Cell {
    int x, y;
    friend auto operator<=>(const Cell&, const Cell&) = default;
  };
  static Cell cell_of(const Vec2& p) {
    return {static_cast<int>(std::floor(p.x())), static_cast<int>(std::floor(p.y()))};
  }

  double curiosity_gain_, fear_gain_, boredom_gain_, distance_scale_, persistence_;
  double fear_decay_s_, reached_m_, vigilant_threshold_, calm_threshold_;
  cranium::TimeMs memory_ms_;
  cranium::TimeMs dread_ms_;
  double dread_radius_;
  struct Failure {
    OdometryPoint target;
    cranium::TimeMs at_ms;
  };
  std::vector<Failure> failures_;

  double curiosity_ = 0.0, fear_ = 0.0, boredom_ = 0.0;
  bool vigilant_ = false;
  cranium::TimeMs last_ms_ = -1;
  std::optional<OdometryPoint> focus_;
  std::vector<Candidate> candidates_;
  std::vector<OdometryPoint> impacts_;
  cranium::ItemId newest_seen_ = 0;
  std::map<Cell, double> visits_;
};

}  // namespace

const RegisterModel<CuriosityModel> registered{
    "curiosity", "rule-based emotions (curiosity, fear, boredom) direct attention (paper 3.2)"};

}  // namespace cera::curiosity_model

#pragma once
// Small pieces shared by the physical layer's processors: reading the proprioceptive state,
// the time of an item, building J / I indexes, and one-line bad-input errors.
#include <algorithm>
#include <cstdlib>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "cera/frames.hpp"
#include "cera/geometry.hpp"
#include "cera/percepts.hpp"
#include "cranium/processor.hpp"

namespace cera::physical {

// The "heading" dimension of I- and CI-indexes: the heading at the place, relative to the
// robot frame the index is given in.
inline constexpr cranium::Dimension kHeading = kHeadingDimension;
// The "range" dimension of sonar J-indexes.
inline constexpr cranium::Dimension kRange{"range"};

// When an item's content happened: its index's timestamp (the workspace sets it at commit
// when the poster did not).
inline cranium::TimeMs time_of(const cranium::ContentItem& item) {
  return item.index.time().value_or(item.created_ms);
}

// The inputs in the order of key(item) (then by id, i.e. commit order): processors get their
// input highest activation first, but sensory data must be taken in the order it happened.
template <class Key>
std::vector<cranium::ItemView> in_order(std::span<const cranium::ItemView> inputs, Key key) {
  std::vector<cranium::ItemView> sorted(inputs.begin(), inputs.end());
  std::sort(sorted.begin(), sorted.end(),
            [&](const cranium::ItemView& a, const cranium::ItemView& b) {
              const auto ka = key(*a), kb = key(*b);
              return ka < kb || (!(kb < ka) && a->id < b->id);
            });
  return sorted;
}

// The BodyState nearest in time to `t` among `bodies` (the live ones, ctx.items<BodyState>(),
// newest first; ties: the later time, then the first listed), or none. With sensing times at
// or after the latest body state this is the latest one.
inline std::optional<cranium::ItemView> body_state_near(std::span<const cranium::ItemView> bodies, cranium::TimeMs t) {
  std::optional<cranium::ItemView> best;
  cranium::TimeMs best_gap = 0;
  cranium::TimeMs best_time = 0;
  for (const cranium::ItemView& v : bodies) {
    const cranium::TimeMs time = v->as<BodyState>().time_ms;
    const cranium::TimeMs gap = std::llabs(time - t);
    if (!best || gap < best_gap || (gap == best_gap && time > best_time)) {
      best = v;
      best_gap = gap;
      best_time = time;
    }
  }
  return best;
}

// The latest BodyState (by its time) among `bodies` (ctx.items<BodyState>(), newest first), or none.
inline std::optional<cranium::ItemView> latest_body_state(std::span<const cranium::ItemView> bodies) {
  const cranium::ItemView* best = nullptr;
  for (const cranium::ItemView& v : bodies) {
    // newest committed first, so a later time must be strictly later to win
    if (!best || v->as<BodyState>().time_ms > (*best)->as<BodyState>().time_ms) best = &v;
  }
  return best ? std::optional(*best) : std::nullopt;
}
inline std::optional<cranium::ItemView> latest_body_state(const cranium::ProcessorContext& ctx) {
  return latest_body_state(ctx.items<BodyState>());
}

// sensing_pose() for inputs in time order: the body states are searched once per distinct
// time (a scan's echoes share theirs), not once per input.
class SensingPoses {
 public:
  explicit SensingPoses(std::span<const cranium::ItemView> bodies) : bodies_(bodies) {}
  Pose2 at(cranium::TimeMs t);

 private:
  std::span<const cranium::ItemView> bodies_;
  bool known_ = false;  // pose_ is sensing_pose(bodies_, t_)
  cranium::TimeMs t_ = 0;
  Pose2 pose_;
};

// The odometry pose the robot sensed from at time `t` (the origin before any body state).
inline Pose2 sensing_pose(std::span<const cranium::ItemView> bodies, cranium::TimeMs t) {
  const std::optional<cranium::ItemView> body = body_state_near(bodies, t);
  return body ? (*body)->as<BodyState>().pose : Pose2{};
}

inline Pose2 SensingPoses::at(cranium::TimeMs t) {
  if (!known_ || t_ != t) {
    pose_ = sensing_pose(bodies_, t);
    t_ = t;
    known_ = true;
  }
  return pose_;
}

// Post options: the index (its referents in the robot frame: the physical workspace's) and the
// ids of the items the new one was made from, and a salience when it must differ from the
// workspace's default.
inline cranium::PostOptions post_options(cranium::ContextIndex index,
                                         std::vector<cranium::ItemId> provenance,
                                         std::optional<double> salience = std::nullopt) {
  cranium::PostOptions o;
  if (!index.referents().empty()) in_frame<RobotFrame>(index);
  o.index = index;
  o.provenance = std::move(provenance);
  o.salience = salience;
  return o;
}

// A J-index with a primary referent j, left and right j-referents and a timestamp.
inline cranium::ContextIndex extent_index(const Vec2& j, const Vec2& left, const Vec2& right,
                                          cranium::TimeMs t) {
  cranium::ContextIndex index;
  index.add_referent(to_referent(j))
      .add_referent(to_referent(left))
      .add_referent(to_referent(right));
  index.set_time(t);
  return index;
}

// An I- or CI-index: the place (robot frame at planning) and the heading there.
inline cranium::ContextIndex place_index(const Pose2& place) {
  cranium::ContextIndex index;
  index.add_referent(to_referent(place.position()));
  index.set(kHeading, place.theta);
  return index;
}

// Throws std::invalid_argument("<processor>: <what>") for bad input data.
[[noreturn]] inline void bad_input(std::string_view processor, const std::string& what) {
  throw std::invalid_argument(std::string(processor) + ": " + what);
}

}  // namespace cera::physical

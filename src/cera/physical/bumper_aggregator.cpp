// Bumper percept aggregator (paper 2.2, 3.1, figures 4 and 13): panels of one array pressed
// together and side by side make one bumper complex percept.
#include <algorithm>
#include <cmath>
#include <set>
#include <string>
#include <tuple>

#include "cera/physical_layer.hpp"
#include "physical/bumper_geometry.hpp"
#include "physical/physical_support.hpp"

namespace cera {

namespace {

struct PanelState {
  bool pressed = false;
  cranium::TimeMs since_ms = 0;  // contact time of the press
  cranium::ItemId percept = 0;   // the press's single percept
  Pose2 sensed_from;
};

// One bumper array's panels (slots into the panel list), right to left: sorted by their angle
// relative to the array's mean direction, so that counter-clockwise is leftwards as seen from
// the robot's centre (for the rear array that runs from the robot's left to its right).
struct PanelArray {
  bool front = true;
  std::vector<std::size_t> slots;
};

std::vector<PanelArray> arrays_of(const std::vector<BumperPanel>& panels) {
  std::vector<PanelArray> arrays;
  for (const bool front : {true, false}) {
    PanelArray a{front, {}};
    double sx = 0.0, sy = 0.0;
    for (std::size_t i = 0; i < panels.size(); ++i) {
      if (panels[i].front != front) continue;
      a.slots.push_back(i);
      sx += std::cos(panels[i].angle);
      sy += std::sin(panels[i].angle);
    }
    if (a.slots.empty()) continue;
    const double centre = std::atan2(sy, sx);
    std::stable_sort(a.slots.begin(), a.slots.end(), [&](std::size_t l, std::size_t r) {
      return wrap_angle(panels[l].angle - centre) < wrap_angle(panels[r].angle - centre);
    });
    arrays.push_back(std::move(a));
  }
  return arrays;
}

}  // namespace

struct BumperAggregator::State {
  std::vector<PanelState> panels;  // parallel to panels_
  std::vector<PanelArray> arrays;
};

BumperAggregator::BumperAggregator(std::vector<BumperPanel> panels, BumperAggregatorConfig config)
    : SpecializedProcessor("bumper_aggregator"),
      panels_(std::move(panels)),
      config_(config),
      state_(std::make_unique<State>()) {
  if (panels_.empty()) physical::bad_input(name(), "needs at least one bumper panel");
  physical::check_panels(name(), panels_);
  if (config_.window_ms < 0) {
    physical::bad_input(name(),
                        "window_ms is " + std::to_string(config_.window_ms) + "; expected >= 0");
  }
  state_->panels.resize(panels_.size());
  state_->arrays = arrays_of(panels_);
}

BumperAggregator::~BumperAggregator() = default;

cranium::Ports BumperAggregator::ports() const {
  return {.inputs = {cranium::type_of<BumperSinglePercept>()},
          .queries = {},
          .outputs = {cranium::type_of<BumperComplexPercept>()}};
}

void BumperAggregator::process(cranium::ProcessorContext& ctx,
                               std::span<const cranium::ItemView> inputs) {
  State& s = *state_;

  // 1. the panels' state, in contact-time order; remember which presses are new
  std::vector<std::size_t> new_presses;
  const auto by_time = [](const cranium::ContentItem& item) { return physical::time_of(item); };
  for (const cranium::ItemView& v : physical::in_order(inputs, by_time)) {
    const BumperSinglePercept& p = v->as<BumperSinglePercept>();
    const std::size_t slot = physical::panel_slot(
        name(), panels_, p.panel, "bumper_single_percept #" + std::to_string(v->id));
    PanelState& panel = s.panels[slot];
    if (!p.pressed) {
      panel = {};
      std::erase(new_presses, slot);
      continue;
    }
    panel = {true, physical::time_of(*v), v->id, p.sensed_from};
    if (std::find(new_presses.begin(), new_presses.end(), slot) == new_presses.end()) {
      new_presses.push_back(slot);
    }
  }

  // 2. each new press's run: grow from it over pressed neighbours while every contact of the
  //    run stays within window_ms of every other (the neighbour nearest in time first)
  std::set<std::tuple<std::size_t, std::size_t, std::size_t>> made;  // (array, first, last)
  for (const std::size_t pressed_slot : new_presses) {
    for (std::size_t a = 0; a < s.arrays.size(); ++a) {
      const std::vector<std::size_t>& order = s.arrays[a].slots;
      const auto at = std::find(order.begin(), order.end(), pressed_slot);
      if (at == order.end()) continue;
      const auto k = static_cast<std::size_t>(at - order.begin());
      const cranium::TimeMs t0 = s.panels[pressed_slot].since_ms;
      std::size_t first = k, last = k;
      cranium::TimeMs earliest = t0, latest = t0;
      const auto fits = [&](std::size_t pos) {
        const PanelState& n = s.panels[order[pos]];
        return n.pressed &&
               std::max(latest, n.since_ms) - std::min(earliest, n.since_ms) <= config_.window_ms;
      };
      for (;;) {
        const bool right = first > 0 && fits(first - 1);
        const bool left = last + 1 < order.size() && fits(last + 1);
        if (!right && !left) break;
        const auto gap = [&](std::size_t pos) {
          return std::llabs(s.panels[order[pos]].since_ms - t0);
        };
        const std::size_t pos =
            right && (!left || gap(first - 1) <= gap(last + 1)) ? --first : ++last;
        earliest = std::min(earliest, s.panels[order[pos]].since_ms);
        latest = std::max(latest, s.panels[order[pos]].since_ms);
      }
      if (!made.emplace(a, first, last).second) continue;

      // 3. the complex percept. Paper figure 13 numbers the front panels b1..b5 from the
      //    robot's left to its right, so b1 = +52 deg (our index 4), b2 = +19 (3), b3 = 0 (2),
      //    b4 = -19 (1), b5 = -52 (0): pressing b2, b3 and b4 gives the run 1..3, whose left
      //    j-referent is b2's left j-referent and whose right j-referent is b4's right one.
      const BumperPanel& rightmost = panels_[order[first]];
      const BumperPanel& leftmost = panels_[order[last]];
      BumperComplexPercept c;
      c.front = s.arrays[a].front;
      c.left_angle = physical::left_edge(leftmost);
      c.right_angle = physical::right_edge(rightmost);
      std::vector<cranium::ItemId> provenance;
      double radius_sum = 0.0;
      const PanelState* earliest_press = nullptr;
      for (std::size_t pos = first; pos <= last; ++pos) {
        const PanelState& n = s.panels[order[pos]];
        c.panels.push_back(panels_[order[pos]].index);
        provenance.push_back(n.percept);
        radius_sum += panels_[order[pos]].radius;
        if (!earliest_press || n.since_ms < earliest_press->since_ms) earliest_press = &n;
      }
      c.sensed_from = earliest_press->sensed_from;
      const double middle =
          wrap_angle(c.right_angle + wrap_angle(c.left_angle - c.right_angle) / 2.0);
      const double radius = radius_sum / static_cast<double>(last - first + 1);
      const cranium::ContextIndex index = physical::extent_index(
          physical::panel_referent(radius, middle),
          physical::panel_referent(leftmost.radius, c.left_angle),
          physical::panel_referent(rightmost.radius, c.right_angle), earliest_press->since_ms);
      ctx.post(std::move(c), physical::post_options(index, std::move(provenance)));
    }
  }
}

}  // namespace cera

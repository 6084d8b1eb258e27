// Sonar scan aggregator: groups the single percepts of one scan (a time context) into a sonar
// scan percept. A scan is posted when every transducer has reported, or, partial, when the
// next scan starts first.
#include <algorithm>
#include <cmath>
#include <optional>
#include <string>

#include "cera/physical_layer.hpp"
#include "physical/physical_support.hpp"
#include "physical/sonar_geometry.hpp"

namespace cera {

namespace {

struct Entry {
  cranium::ItemId id = 0;
  cranium::TimeMs time_ms = 0;
  SonarSinglePercept percept;
};

}  // namespace

struct SonarScanAggregator::State {
  std::optional<std::uint64_t> open;          // the scan being collected
  std::vector<std::optional<Entry>> entries;  // by transducer
  int count = 0;
  std::optional<std::uint64_t> last_posted;  // readings of this scan or older come too late
};

SonarScanAggregator::SonarScanAggregator(int transducer_count)
    : SpecializedProcessor("sonar_scan_aggregator"),
      transducer_count_(transducer_count),
      state_(std::make_unique<State>()) {
  if (transducer_count_ < 1) {
    physical::bad_input(
        name(), "transducer count is " + std::to_string(transducer_count_) + "; expected >= 1");
  }
  state_->entries.resize(static_cast<std::size_t>(transducer_count_));
}

SonarScanAggregator::~SonarScanAggregator() = default;

cranium::Ports SonarScanAggregator::ports() const {
  return {.inputs = {cranium::type_of<SonarSinglePercept>()},
          .queries = {},
          .outputs = {cranium::type_of<SonarScanPercept>()}};
}

namespace {

// The scan percept of the collected entries; readings sorted by transducer.
void post_scan(cranium::ProcessorContext& ctx, std::uint64_t scan,
               const std::vector<std::optional<Entry>>& entries) {
  SonarScanPercept out;
  out.scan = scan;
  std::vector<cranium::ItemId> provenance;
  const Entry* first = nullptr;  // the earliest reading: the scan's time and pose
  std::optional<Vec2> nearest, leftmost, rightmost;
  double max_range = 0.0;
  for (const std::optional<Entry>& e : entries) {
    if (!e) continue;
    const SonarSinglePercept& p = e->percept;
    out.readings.push_back({p.transducer, p.range_m, p.echo, p.sensor_position, p.sensor_heading,
                            p.cone_half_angle, p.max_range});
    provenance.push_back(e->id);
    if (!first || e->time_ms < first->time_ms) first = &*e;
    max_range = std::max(max_range, p.max_range);
    if (!p.echo) continue;
    const Vec2 point = physical::reading_point(p);
    const double bearing = std::atan2(point.y(), point.x());
    if (!nearest || point.norm() < nearest->norm()) nearest = point;
    if (!leftmost || bearing > std::atan2(leftmost->y(), leftmost->x())) leftmost = point;
    if (!rightmost || bearing < std::atan2(rightmost->y(), rightmost->x())) rightmost = point;
  }
  out.sensed_from = first->percept.sensed_from;
  // CJ: the nearest echo, the echoes of largest and smallest bearing; without any echo,
  // ahead at max range
  const Vec2 ahead{max_range, 0.0};
  const cranium::ContextIndex index = physical::extent_index(
      nearest.value_or(ahead), leftmost.value_or(ahead), rightmost.value_or(ahead), first->time_ms);
  ctx.post(std::move(out), physical::post_options(index, std::move(provenance)));
}

}  // namespace

void SonarScanAggregator::process(cranium::ProcessorContext& ctx,
                                  std::span<const cranium::ItemView> inputs) {
  State& s = *state_;
  const auto close_open = [&](bool post) {
    if (post && s.count > 0) post_scan(ctx, *s.open, s.entries);
    s.last_posted = s.open;
    s.open.reset();
    s.count = 0;
    for (auto& e : s.entries) e.reset();
  };

  const auto by_scan = [](const cranium::ContentItem& item) {
    const SonarSinglePercept& p = item.as<SonarSinglePercept>();
    return std::tuple(p.scan, physical::time_of(item), p.transducer);
  };
  for (const cranium::ItemView& v : physical::in_order(inputs, by_scan)) {
    const SonarSinglePercept& p = v->as<SonarSinglePercept>();
    if (p.transducer < 0 || p.transducer >= transducer_count_) {
      physical::bad_input(name(), "sonar_single_percept #" + std::to_string(v->id) +
                                      " names transducer " + std::to_string(p.transducer) +
                                      "; expected 0.." + std::to_string(transducer_count_ - 1));
    }
    if (s.last_posted && p.scan <= *s.last_posted) continue;  // its scan has been posted
    if (s.open && p.scan > *s.open) close_open(true);         // a later scan: post the partial one
    if (!s.open) s.open = p.scan;
    std::optional<Entry>& slot = s.entries[static_cast<std::size_t>(p.transducer)];
    if (!slot) ++s.count;
    slot = Entry{v->id, physical::time_of(*v), p};
    if (s.count == transducer_count_) close_open(true);
  }
}

}  // namespace cera

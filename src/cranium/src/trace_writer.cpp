#include "trace_writer.hpp"

#include "producer_names.hpp"
#include "trace_fields.hpp"

namespace cranium::detail {

namespace {

// [[id, activation], ...]
template <class Pairs>
void id_activation_pairs(JsonWriter& out, const Pairs& pairs) {
  out.begin_array();
  for (const auto& [id, activation] : pairs) {
    out.begin_array().value(static_cast<std::uint64_t>(id)).value(activation).end_array();
  }
  out.end_array();
}

}  // namespace

TraceWriter::TraceWriter(TraceSink* sink, std::uint32_t events, const std::string& workspace,
                         const AgentClock& clock)
    : sink_(sink),
      queue_(sink ? sink->queue() : nullptr),
      events_(events),
      workspace_(producer_name(workspace)),  // a queued line may outlive the workspace
      clock_(clock) {}

// --- recorded ------------------------------------------------------------------------------

void TraceWriter::post(const ItemPtr& item, double activation) {
  record([&](TraceRecords& r, LineHead h) { r.post(h, item, activation); });
}

void TraceWriter::evict(const ContentItem& item, double activation) {
  record([&](TraceRecords& r, LineHead h) { r.evict(h, item.id, item.type->name, activation); });
}

void TraceWriter::expire(const ContentItem& item) {
  record([&](TraceRecords& r, LineHead h) { r.expire(h, item.id, item.type->name); });
}

void TraceWriter::dispatch(std::string_view processor, double activation, std::span<const ItemView> inputs) {
  record([&](TraceRecords& r, LineHead h) { r.dispatch(h, processor, activation, inputs); });
}

void TraceWriter::forward(const ContentItem& item, std::string_view target, LinkPolicy policy) {
  record([&](TraceRecords& r, LineHead h) { r.forward(h, item.id, item.type->name, target, policy); });
}

void TraceWriter::competition(double threshold, const std::optional<ContextCommand>& context,
                              std::span<const ItemView> winners, std::span<const CompetingType> types) {
  record([&](TraceRecords& r, LineHead h) {
    r.competition(h, threshold, context ? &context->target : nullptr, winners, types);
  });
}

// --- formatted at once ---------------------------------------------------------------------

JsonWriter& TraceWriter::begin(std::string_view event) {
  begin_line(out_, clock_.now(), workspace_, event);
  return out_;
}

void TraceWriter::end() {
  out_.end_object();
  sink_->write_line(out_.str());
}

void TraceWriter::activations(std::span<const std::pair<ItemId, double>> items) {
  begin("activation");
  out_.key("items");
  id_activation_pairs(out_, items);
  end();
}

void TraceWriter::win(std::span<const ItemView> winners) {
  begin("win");
  out_.key("winners").begin_array();
  for (const ItemView& w : winners) {
    out_.begin_array().value(static_cast<std::uint64_t>(w->id)).value(w.activation).end_array();
  }
  out_.end_array();
  end();
}

void TraceWriter::context(const ContextCommand& command) {
  begin("context");
  out_.key("target").begin_object();
  write_index(out_, command.target, nullptr);
  out_.end_object();
  out_.key("weights").begin_object();
  out_.field("location", command.weights.location);
  out_.field("time", command.weights.time);
  if (!command.weights.dimensions.empty()) {
    out_.key("dims").begin_object();
    for (const auto& [dim, weight] : command.weights.dimensions) out_.field(dim.name(), weight);
    out_.end_object();
  }
  out_.end_object();
  out_.field("metric", to_string(command.metric));
  out_.field("kernel", to_string(command.kernel.shape));
  out_.field("scale", command.kernel.scale);
  end();
}

void TraceWriter::parameters(const ParameterCommand& c) {
  begin("params");
  if (c.item_threshold) out_.field("item_threshold", *c.item_threshold);
  if (c.processor_threshold) out_.field("processor_threshold", *c.processor_threshold);
  if (c.decay_rate_per_s) out_.field("decay_rate_per_s", *c.decay_rate_per_s);
  if (c.capacity) out_.field("capacity", static_cast<std::uint64_t>(*c.capacity));
  if (c.winners_per_cycle) out_.field("winners_per_cycle", static_cast<std::uint64_t>(*c.winners_per_cycle));
  if (c.item_ttl_ms) out_.field("item_ttl_ms", static_cast<std::int64_t>(*c.item_ttl_ms));
  end();
}

void TraceWriter::error(std::string_view processor, std::string_view what) {
  begin("error");
  out_.field("proc", processor);
  out_.field("what", what);
  end();
}

}  // namespace cranium::detail

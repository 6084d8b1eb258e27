#include "trace_writer.hpp"

namespace cranium::detail {

namespace {

std::string_view to_string(Kernel::Shape s) {
  switch (s) {
    case Kernel::Shape::inverse: return "inverse";
    case Kernel::Shape::gaussian: return "gaussian";
    case Kernel::Shape::linear: return "linear";
  }
  return "unknown";
}

std::string_view to_string(LocationMetric m) {
  return m == LocationMetric::euclidean ? "euclidean" : "bearing";
}

std::string_view to_string(LinkPolicy p) {
  return p == LinkPolicy::every_item ? "every_item" : "winners";
}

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

JsonWriter& TraceWriter::begin(std::string_view event) {
  out_.clear();
  out_.begin_object();
  line_time_ = clock_.now();
  out_.field("t", static_cast<std::int64_t>(line_time_));
  out_.field("ws", std::string_view(workspace_));
  out_.field("ev", event);
  return out_;
}

void TraceWriter::end() {
  out_.end_object();
  sink_->write_line(out_.str());
}

void TraceWriter::referents(const ContextIndex* index) {
  out_.key("j").begin_array();
  if (index) {
    for (const Referent& r : index->referents()) {
      const double xyz[3] = {r.x, r.y, r.z};
      out_.values(xyz);
    }
  }
  out_.end_array();
}

void TraceWriter::index(const ContextIndex& index, bool time_unless_line_time) {
  referents(&index);
  if (const auto t = index.time(); t && !(time_unless_line_time && *t == line_time_)) {
    out_.field("time", static_cast<std::int64_t>(*t));
  }
  if (index.dimension_count() > 0) {
    out_.key("dims").begin_object();
    for (std::size_t i = 0; i < index.dimension_count(); ++i) {
      const auto [dim, value] = index.dimension(i);
      out_.field(dim.name(), value);
    }
    out_.end_object();
  }
}

void TraceWriter::post(const ContentItem& item, double activation) {
  begin("post");
  out_.field("id", static_cast<std::uint64_t>(item.id));
  out_.field("type", item.type->name);
  out_.field("by", item.producer);
  out_.field("activation", activation);
  out_.field("salience", item.salience);
  if (item.signal != Signal::none) out_.field("signal", cranium::to_string(item.signal));
  out_.key("from").begin_array();
  for (const ItemId id : item.provenance) out_.value(static_cast<std::uint64_t>(id));
  out_.end_array();
  index(item.index, true);  // most items are indexed at the time they are posted
  out_.key("data").begin_object();
  if (item.payload) item.payload->describe(out_);
  out_.end_object();
  end();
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
  index(command.target, false);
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

void TraceWriter::dispatch(std::string_view processor, double activation,
                           std::span<const ItemView> inputs) {
  begin("dispatch");
  out_.field("proc", processor);
  out_.field("activation", activation);
  out_.key("inputs").begin_array();
  for (const ItemView& v : inputs) out_.value(static_cast<std::uint64_t>(v->id));
  out_.end_array();
  end();
}

void TraceWriter::evict(const ContentItem& item, double activation) {
  begin("evict");
  out_.field("id", static_cast<std::uint64_t>(item.id));
  out_.field("type", item.type->name);
  out_.field("activation", activation);
  end();
}

void TraceWriter::expire(const ContentItem& item) {
  begin("expire");
  out_.field("id", static_cast<std::uint64_t>(item.id));
  out_.field("type", item.type->name);
  end();
}

void TraceWriter::forward(const ContentItem& item, std::string_view target, LinkPolicy policy) {
  begin("forward");
  out_.field("id", static_cast<std::uint64_t>(item.id));
  out_.field("type", item.type->name);
  out_.field("to", target);
  out_.field("policy", to_string(policy));
  end();
}

void TraceWriter::error(std::string_view processor, std::string_view what) {
  begin("error");
  out_.field("proc", processor);
  out_.field("what", what);
  end();
}

void TraceWriter::competition(double threshold, const std::optional<ContextCommand>& context,
                              std::span<const ItemView> winners, std::span<const CompetingType> types) {
  begin("competition");
  out_.field("threshold", threshold);
  referents(context ? &context->target : nullptr);
  out_.key("winners").begin_array();
  for (const ItemView& w : winners) out_.value(static_cast<std::uint64_t>(w->id));
  out_.end_array();
  out_.key("candidates").begin_object();
  for (const CompetingType& t : types) {
    out_.key(t.type).begin_object();
    out_.field("n", static_cast<std::uint64_t>(t.count));
    out_.key("best").begin_array();
    for (const auto& [id, activation] : t.best) {
      // 3 decimals: what a reader compares; every further digit is new each cycle and costs
      // a tenth of the record's compressed size
      out_.begin_array().value(static_cast<std::uint64_t>(id)).decimal(activation, 3).end_array();
    }
    out_.end_array().end_object();
  }
  out_.end_object();
  end();
}

}  // namespace cranium::detail

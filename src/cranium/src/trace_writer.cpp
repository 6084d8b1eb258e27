#include "trace_writer.hpp"

#include <type_traits>
#include <vector>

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

// {"t":..,"ws":..,"ev":.. : every line's head
JsonWriter& head(JsonWriter& out, TimeMs t, std::string_view workspace, std::string_view event) {
  out.begin_object();
  out.field("t", static_cast<std::int64_t>(t));
  out.field("ws", workspace);
  out.field("ev", event);
  return out;
}

// "j": [[x,y,z], ...], empty without an index
void referents(JsonWriter& out, const ContextIndex* index) {
  out.key("j").begin_array();
  if (index) {
    for (const Referent& r : index->referents()) {
      const double xyz[3] = {r.x, r.y, r.z};
      out.values(xyz);
    }
  }
  out.end_array();
}

// "j", "time" and "dims" fields; "time" is left out when asked and equal to the line's time
void index_fields(JsonWriter& out, const ContextIndex& index, bool time_unless_line_time, TimeMs line_time) {
  referents(out, &index);
  if (const auto t = index.time(); t && !(time_unless_line_time && *t == line_time)) {
    out.field("time", static_cast<std::int64_t>(*t));
  }
  if (index.dimension_count() > 0) {
    out.key("dims").begin_object();
    for (std::size_t i = 0; i < index.dimension_count(); ++i) {
      const auto [dim, value] = index.dimension(i);
      out.field(dim.name(), value);
    }
    out.end_object();
  }
}

void post_line(JsonWriter& out, TimeMs t, std::string_view workspace, const ContentItem& item, double activation) {
  head(out, t, workspace, "post");
  out.field("id", static_cast<std::uint64_t>(item.id));
  out.field("type", item.type->name);
  out.field("by", item.producer);
  out.field("activation", activation);
  out.field("salience", item.salience);
  if (item.signal != Signal::none) out.field("signal", cranium::to_string(item.signal));
  out.key("from").begin_array();
  for (const ItemId id : item.provenance) out.value(static_cast<std::uint64_t>(id));
  out.end_array();
  index_fields(out, item.index, true, t);  // most items are indexed at the time they are posted
  out.key("data").begin_object();
  if (item.payload) item.payload->describe(out);
  out.end_object();
  out.end_object();
}

// evict (with the activation) and expire (without)
void drop_line(JsonWriter& out, TimeMs t, std::string_view workspace, ItemId id, std::string_view type,
               const std::optional<double>& activation) {
  head(out, t, workspace, activation ? "evict" : "expire");
  out.field("id", static_cast<std::uint64_t>(id));
  out.field("type", type);
  if (activation) out.field("activation", *activation);
  out.end_object();
}

void forward_line(JsonWriter& out, TimeMs t, std::string_view workspace, ItemId id, std::string_view type,
                  std::string_view target, LinkPolicy policy) {
  head(out, t, workspace, "forward");
  out.field("id", static_cast<std::uint64_t>(id));
  out.field("type", type);
  out.field("to", target);
  out.field("policy", to_string(policy));
  out.end_object();
}

template <class Ids>
void dispatch_line(JsonWriter& out, TimeMs t, std::string_view workspace, std::string_view processor, double activation,
                   const Ids& inputs) {
  head(out, t, workspace, "dispatch");
  out.field("proc", processor);
  out.field("activation", activation);
  out.key("inputs").begin_array();
  for (const auto& v : inputs) {
    if constexpr (std::is_same_v<std::decay_t<decltype(v)>, ItemView>) out.value(static_cast<std::uint64_t>(v->id));
    else out.value(static_cast<std::uint64_t>(v));
  }
  out.end_array();
  out.end_object();
}

template <class Ids>
void competition_line(JsonWriter& out, TimeMs t, std::string_view workspace, double threshold,
                      const ContextIndex* target, const Ids& winners, std::span<const CompetingType> types) {
  head(out, t, workspace, "competition");
  out.field("threshold", threshold);
  referents(out, target);
  out.key("winners").begin_array();
  for (const auto& w : winners) {
    if constexpr (std::is_same_v<std::decay_t<decltype(w)>, ItemView>) out.value(static_cast<std::uint64_t>(w->id));
    else out.value(static_cast<std::uint64_t>(w));
  }
  out.end_array();
  out.key("candidates").begin_object();
  for (const CompetingType& c : types) {
    out.key(c.type).begin_object();
    out.field("n", static_cast<std::uint64_t>(c.count));
    out.key("best").begin_array();
    for (const auto& [id, activation] : c.best) {
      // 3 decimals: what a reader compares; every further digit is new each cycle and costs
      // a tenth of the record's compressed size
      out.begin_array().value(static_cast<std::uint64_t>(id)).decimal(activation, 3).end_array();
    }
    out.end_array().end_object();
  }
  out.end_object();
  out.end_object();
}

}  // namespace

JsonWriter& TraceWriter::begin(std::string_view event) {
  out_.clear();
  line_time_ = clock_.now();
  return head(out_, line_time_, workspace_, event);
}

void TraceWriter::end() {
  out_.end_object();
  sink_->write_line(out_.str());
}

template <class Format>
void TraceWriter::emit(Format format) {
  if (later_) {
    sink_->write_later([name = name_, format = std::move(format)](JsonWriter& out) { format(out, *name); });
    return;
  }
  out_.clear();
  format(out_, std::string_view(workspace_));
  sink_->write_line(out_.str());
}

void TraceWriter::post(const ItemPtr& item, double activation) {
  const TimeMs t = clock_.now();
  if (later_) {
    emit([item, activation, t](JsonWriter& out, std::string_view ws) { post_line(out, t, ws, *item, activation); });
  } else {
    const ContentItem& i = *item;
    emit([&i, activation, t](JsonWriter& out, std::string_view ws) { post_line(out, t, ws, i, activation); });
  }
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
  index_fields(out_, command.target, false, line_time_);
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
  const TimeMs t = clock_.now();
  if (later_) {
    std::vector<ItemId> ids;
    ids.reserve(inputs.size());
    for (const ItemView& v : inputs) ids.push_back(v->id);
    emit([name = std::string(processor), activation, ids = std::move(ids), t](JsonWriter& out, std::string_view ws) {
      dispatch_line(out, t, ws, name, activation, ids);
    });
  } else {
    emit([processor, activation, inputs, t](JsonWriter& out, std::string_view ws) {
      dispatch_line(out, t, ws, processor, activation, inputs);
    });
  }
}

void TraceWriter::evict(const ContentItem& item, double activation) {
  const TimeMs t = clock_.now();
  emit([id = item.id, type = item.type->name, activation, t](JsonWriter& out, std::string_view ws) {
    drop_line(out, t, ws, id, type, activation);
  });
}

void TraceWriter::expire(const ContentItem& item) {
  const TimeMs t = clock_.now();
  emit([id = item.id, type = item.type->name, t](JsonWriter& out, std::string_view ws) {
    drop_line(out, t, ws, id, type, std::nullopt);
  });
}

void TraceWriter::forward(const ContentItem& item, std::string_view target, LinkPolicy policy) {
  const TimeMs t = clock_.now();
  if (later_) {
    emit([id = item.id, type = item.type->name, to = std::string(target), policy, t](JsonWriter& out, std::string_view ws) {
      forward_line(out, t, ws, id, type, to, policy);
    });
  } else {
    emit([id = item.id, type = item.type->name, target, policy, t](JsonWriter& out, std::string_view ws) {
      forward_line(out, t, ws, id, type, target, policy);
    });
  }
}

void TraceWriter::error(std::string_view processor, std::string_view what) {
  begin("error");
  out_.field("proc", processor);
  out_.field("what", what);
  end();
}

void TraceWriter::competition(double threshold, const std::optional<ContextCommand>& context,
                              std::span<const ItemView> winners, std::span<const CompetingType> types) {
  const TimeMs t = clock_.now();
  if (!later_) {
    emit([&](JsonWriter& out, std::string_view ws) {
      competition_line(out, t, ws, threshold, context ? &context->target : nullptr, winners, types);
    });
    return;
  }
  // copies: the type names are the types' own (they live as long as the process)
  std::optional<ContextIndex> target;
  if (context) target = context->target;
  std::vector<ItemId> ids;
  ids.reserve(winners.size());
  for (const ItemView& w : winners) ids.push_back(w->id);
  std::vector<std::pair<ItemId, double>> best;
  for (const CompetingType& c : types) best.insert(best.end(), c.best.begin(), c.best.end());
  std::vector<CompetingType> listed(types.begin(), types.end());
  emit([threshold, target = std::move(target), ids = std::move(ids), best = std::move(best),
        listed = std::move(listed), t](JsonWriter& out, std::string_view ws) {
    std::vector<CompetingType> typed = listed;
    std::size_t first = 0;
    for (CompetingType& c : typed) {  // their best, now in `best`
      c.best = std::span<const std::pair<ItemId, double>>(best).subspan(first, c.best.size());
      first += c.best.size();
    }
    competition_line(out, t, ws, threshold, target ? &*target : nullptr, ids, typed);
  });
}

}  // namespace cranium::detail

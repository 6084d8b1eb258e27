#include "trace_records.hpp"

#include <algorithm>

#include "trace_fields.hpp"

namespace cranium::detail {

TraceRecords::Record& TraceRecords::add(Kind kind, LineHead h) {
  Record& r = records_.emplace_back();
  r.kind = kind;
  r.t = h.t;
  r.ws = h.ws;
  return r;
}

void TraceRecords::push_name(std::string_view s) {
  words_.push_back(Word{.s = s.data()});
  push(s.size());
}

void TraceRecords::post(LineHead h, ItemPtr item, double activation) {
  Record& r = add(Kind::post, h);
  r.item = std::move(item);
  r.value = activation;
}

void TraceRecords::evict(LineHead h, ItemId id, std::string_view type, double activation) {
  Record& r = add(Kind::evict, h);
  r.id = id;
  r.name = type;
  r.value = activation;
}

void TraceRecords::expire(LineHead h, ItemId id, std::string_view type) {
  Record& r = add(Kind::expire, h);
  r.id = id;
  r.name = type;
}

void TraceRecords::dispatch(LineHead h, std::string_view processor, double activation,
                            std::span<const ItemView> inputs) {
  Record& r = add(Kind::dispatch, h);
  r.name = processor;
  r.value = activation;
  r.first = static_cast<std::uint32_t>(words_.size());
  r.count = static_cast<std::uint32_t>(inputs.size());
  for (const ItemView& v : inputs) push(v->id);
}

void TraceRecords::forward(LineHead h, ItemId id, std::string_view type, std::string_view target, LinkPolicy policy) {
  Record& r = add(Kind::forward, h);
  r.id = id;
  r.name = type;
  r.target = target;
  r.policy = policy;
}

// words: the referents (count, then x, y, z each), the winners (count, ids), the types (count,
// then each: name, n, the best (count, then id and activation each))
void TraceRecords::competition(LineHead h, double threshold, const ContextIndex* context,
                               std::span<const ItemView> winners, std::span<const CompetingType> types) {
  Record& r = add(Kind::competition, h);
  r.value = threshold;
  r.first = static_cast<std::uint32_t>(words_.size());
  const std::span<const Referent> referents = context ? context->referents() : std::span<const Referent>();
  push(referents.size());
  for (const Referent& j : referents) {
    push_double(j.x);
    push_double(j.y);
    push_double(j.z);
  }
  push(winners.size());
  for (const ItemView& w : winners) push(w->id);
  push(types.size());
  for (const CompetingType& t : types) {
    push_name(t.type);
    push(t.count);
    push(t.best.size());
    for (const auto& [id, activation] : t.best) {
      push(id);
      push_double(activation);
    }
  }
  r.count = static_cast<std::uint32_t>(words_.size()) - r.first;
}

void TraceRecords::line(std::string_view json_object) {
  Record& r = add(Kind::line, {});
  r.first = static_cast<std::uint32_t>(text_.size());
  r.count = static_cast<std::uint32_t>(json_object.size());
  text_.append(json_object);
}

void TraceRecords::write_to(TraceSink& sink, JsonWriter& out) const {
  for (const Record& r : records_) {
    if (r.kind == Kind::line) {
      sink.write_line(std::string_view(text_).substr(r.first, r.count));
      continue;
    }
    format(r, out);
    sink.write_line(out.str());
  }
}

void TraceRecords::clear() {
  records_.clear();
  words_.clear();
  text_.clear();
}

void TraceRecords::truncate(Mark m) {
  records_.resize(std::min(records_.size(), m.records));
  words_.resize(std::min(words_.size(), m.words));
  text_.resize(std::min(text_.size(), m.text));
}

void TraceRecords::swap(TraceRecords& other) noexcept {
  records_.swap(other.records_);
  words_.swap(other.words_);
  text_.swap(other.text_);
}

void TraceRecords::format(const Record& r, JsonWriter& out) const {
  switch (r.kind) {
    case Kind::post: {
      const ContentItem& item = *r.item;
      begin_line(out, r.t, r.ws, "post");
      out.field("id", static_cast<std::uint64_t>(item.id));
      out.field("type", item.type->name);
      out.field("by", item.producer);
      out.field("activation", r.value);
      out.field("salience", item.salience);
      if (item.signal != Signal::none) out.field("signal", cranium::to_string(item.signal));
      out.key("from").begin_array();
      for (const ItemId id : item.provenance) out.value(static_cast<std::uint64_t>(id));
      out.end_array();
      write_index(out, item.index, &r.t);  // most items are indexed at the time they are posted
      out.key("data").begin_object();
      if (item.payload) item.payload->describe(out);
      out.end_object();
      break;
    }
    case Kind::evict:
      begin_line(out, r.t, r.ws, "evict");
      out.field("id", static_cast<std::uint64_t>(r.id));
      out.field("type", r.name);
      out.field("activation", r.value);
      break;
    case Kind::expire:
      begin_line(out, r.t, r.ws, "expire");
      out.field("id", static_cast<std::uint64_t>(r.id));
      out.field("type", r.name);
      break;
    case Kind::dispatch:
      begin_line(out, r.t, r.ws, "dispatch");
      out.field("proc", r.name);
      out.field("activation", r.value);
      out.key("inputs").begin_array();
      for (std::uint32_t i = 0; i < r.count; ++i) out.value(words_[r.first + i].u);
      out.end_array();
      break;
    case Kind::forward:
      begin_line(out, r.t, r.ws, "forward");
      out.field("id", static_cast<std::uint64_t>(r.id));
      out.field("type", r.name);
      out.field("to", r.target);
      out.field("policy", to_string(r.policy));
      break;
    case Kind::competition: format_competition(r, out); break;
    case Kind::line: break;  // written as it is (write_to)
  }
  out.end_object();
}

void TraceRecords::format_competition(const Record& r, JsonWriter& out) const {
  const Word* w = words_.data() + r.first;
  begin_line(out, r.t, r.ws, "competition");
  out.field("threshold", r.value);
  out.key("j").begin_array();
  for (std::uint64_t n = (w++)->u; n > 0; --n, w += 3) {
    const double xyz[3] = {w[0].d, w[1].d, w[2].d};
    out.values(xyz);
  }
  out.end_array();
  out.key("winners").begin_array();
  for (std::uint64_t n = (w++)->u; n > 0; --n) out.value((w++)->u);
  out.end_array();
  out.key("candidates").begin_object();
  for (std::uint64_t types = (w++)->u; types > 0; --types) {
    const std::string_view name(w[0].s, w[1].u);
    w += 2;
    out.key(name).begin_object();
    out.field("n", (w++)->u);
    out.key("best").begin_array();
    for (std::uint64_t n = (w++)->u; n > 0; --n, w += 2) {
      // 3 decimals: what a reader compares; every further digit is new each cycle and costs
      // a tenth of the record's compressed size
      out.begin_array().value(w[0].u).decimal(w[1].d, 3).end_array();
    }
    out.end_array().end_object();
  }
  out.end_object();
}

}  // namespace cranium::detail

#include "trace_fields.hpp"

namespace cranium::detail {

void begin_line(JsonWriter& out, TimeMs t, std::string_view ws, std::string_view event) {
  out.clear();
  out.begin_object();
  out.field("t", static_cast<std::int64_t>(t));
  out.field("ws", ws);
  out.field("ev", event);
}

void write_referents(JsonWriter& out, const ContextIndex* index) {
  out.key("j").begin_array();
  if (index) {
    for (const Referent& r : index->referents()) {
      const double xyz[3] = {r.x, r.y, r.z};
      out.values(xyz);
    }
  }
  out.end_array();
}

void write_index(JsonWriter& out, const ContextIndex& index, const TimeMs* line_time) {
  write_referents(out, &index);
  if (const auto t = index.time(); t && !(line_time && *t == *line_time)) {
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

}  // namespace cranium::detail

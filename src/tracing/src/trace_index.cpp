#include "tracing/trace_index.hpp"

#include <stdexcept>

#include <nlohmann/json.hpp>

namespace tracing {

namespace {

using nlohmann::json;

constexpr std::string_view kFormat = "cera-trace-index";
constexpr int kVersion = 1;

std::string_view to_string(Compression c) { return c == Compression::zstd ? "zstd" : "none"; }

template <class T>
T field(const json& j, const char* name, const std::string& where) {
  const auto it = j.find(name);
  if (it == j.end()) throw std::invalid_argument(where + ": expected a field \"" + name + "\"");
  try {
    return it->get<T>();
  } catch (const json::exception&) {
    throw std::invalid_argument(where + ": field \"" + name + "\" has the wrong type");
  }
}

}  // namespace

bool FrameInfo::holds_post(std::uint64_t id) const {
  for (const auto& [ws, range] : posts) {
    if (id >= range.first && id <= range.second) return true;
  }
  return false;
}

std::uint64_t TraceIndex::raw_bytes() const {
  std::uint64_t n = 0;
  for (const FrameInfo& f : frames) n += f.raw_bytes;
  return n;
}

std::string to_json(const TraceIndex& index) {
  json frames = json::array();
  for (const FrameInfo& f : index.frames) {
    json posts = json::object();
    for (const auto& [ws, range] : f.posts) posts[ws] = {range.first, range.second};
    frames.push_back({{"offset", f.offset}, {"bytes", f.bytes}, {"raw_bytes", f.raw_bytes},
                      {"first_line", f.first_line}, {"lines", f.lines}, {"t_first", f.t_first},
                      {"t_min", f.t_min}, {"t_max", f.t_max}, {"posts", posts}});
  }
  // ordered_json keeps the documented field order
  nlohmann::ordered_json out;
  out["format"] = kFormat;
  out["version"] = kVersion;
  out["trace"] = index.trace;
  out["compression"] = to_string(index.compression);
  out["frame_span_ms"] = index.frame_span_ms;
  out["bytes"] = index.bytes();
  out["raw_bytes"] = index.raw_bytes();
  out["lines"] = index.lines();
  out["frames"] = frames;
  std::string text = out.dump();
  text += '\n';
  return text;
}

namespace {

TraceIndex read_index(std::string_view text) {
  const json j = json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object()) throw std::invalid_argument("expected a JSON object (the trace's index)");
  if (j.value("format", std::string()) != kFormat) {
    throw std::invalid_argument("expected \"format\":\"" + std::string(kFormat) + "\"");
  }
  if (field<int>(j, "version", "the index") != kVersion) {
    throw std::invalid_argument("expected \"version\":" + std::to_string(kVersion));
  }
  TraceIndex index;
  index.trace = field<std::string>(j, "trace", "the index");
  if (index.trace.empty() || index.trace.find('/') != std::string::npos) {
    throw std::invalid_argument("expected \"trace\" to name a file beside the index");
  }
  const std::string compression = field<std::string>(j, "compression", "the index");
  if (compression == "zstd") index.compression = Compression::zstd;
  else if (compression == "none") index.compression = Compression::none;
  else throw std::invalid_argument("expected \"compression\" to be \"zstd\" or \"none\", not \"" + compression + "\"");
  index.frame_span_ms = field<TimeMs>(j, "frame_span_ms", "the index");
  const json frames = field<json>(j, "frames", "the index");
  if (!frames.is_array()) throw std::invalid_argument("expected \"frames\" to be an array");
  std::uint64_t offset = 0;
  std::uint64_t line = 0;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const std::string where = "frame " + std::to_string(i);
    const json& f = frames[i];
    if (!f.is_object()) throw std::invalid_argument(where + ": expected an object");
    FrameInfo info;
    info.offset = field<std::uint64_t>(f, "offset", where);
    info.bytes = field<std::uint64_t>(f, "bytes", where);
    info.raw_bytes = field<std::uint64_t>(f, "raw_bytes", where);
    info.first_line = field<std::uint64_t>(f, "first_line", where);
    info.lines = field<std::uint64_t>(f, "lines", where);
    info.t_first = field<TimeMs>(f, "t_first", where);
    info.t_min = field<TimeMs>(f, "t_min", where);
    info.t_max = field<TimeMs>(f, "t_max", where);
    if (info.offset != offset || info.first_line != line) {
      throw std::invalid_argument(where + ": expected it to start where the frame before it ended");
    }
    if (info.t_min > info.t_first || info.t_first > info.t_max) {
      throw std::invalid_argument(where + ": expected t_min <= t_first <= t_max");
    }
    const json posts = field<json>(f, "posts", where);
    if (!posts.is_object()) throw std::invalid_argument(where + ": expected \"posts\" to be an object");
    for (const auto& [ws, range] : posts.items()) {
      if (!range.is_array() || range.size() != 2) throw std::invalid_argument(where + ": expected posts as [min id, max id]");
      info.posts[ws] = {range[0].get<std::uint64_t>(), range[1].get<std::uint64_t>()};
    }
    offset += info.bytes;
    line += info.lines;
    index.frames.push_back(std::move(info));
  }
  if (field<std::uint64_t>(j, "bytes", "the index") != index.bytes() ||
      field<std::uint64_t>(j, "lines", "the index") != index.lines()) {
    throw std::invalid_argument("expected \"bytes\" and \"lines\" to be the frames' sums");
  }
  return index;
}

}  // namespace

TraceIndex parse_index(std::string_view text) {
  try {
    return read_index(text);
  } catch (const json::exception& e) {
    throw std::invalid_argument(std::string("expected the index's fields as documented (") + e.what() + ")");
  }
}

}  // namespace tracing

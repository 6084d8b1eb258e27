#include "experiments/mcap_export.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <unordered_map>
#include <vector>

#include <nlohmann/json.hpp>

#include "experiments/output_files.hpp"
#include "trace_scan.hpp"
#include "mcap/mcap_writer.hpp"
#include "tracing/trace_reader.hpp"

namespace experiments {

namespace {

using nlohmann::json;
using tracing::LineHead;
using tracing::TimeMs;

constexpr int kSonars = 8;
constexpr int kBumperPanels = 10;

// JSON schemas of the channels. The foxglove.* ones have the fields Foxglove's schemas of those
// names give them, so that its 3D panel draws them.
constexpr const char* kTimestamp =
    R"({"type":"object","properties":{"sec":{"type":"integer"},"nsec":{"type":"integer"}}})";

std::string object_schema(const std::string& title, const std::string& properties) {
  return R"({"title":")" + title + R"(","type":"object","properties":{"timestamp":)" + kTimestamp + "," + properties + "}}";
}

const std::string kVector3 = R"({"type":"object","properties":{"x":{"type":"number"},"y":{"type":"number"},"z":{"type":"number"}}})";
const std::string kQuaternion =
    R"({"type":"object","properties":{"x":{"type":"number"},"y":{"type":"number"},"z":{"type":"number"},"w":{"type":"number"}}})";
const std::string kPose = R"({"type":"object","properties":{"position":)" + kVector3 + R"(,"orientation":)" + kQuaternion + "}}";

std::string pose_schema() { return object_schema("foxglove.PoseInFrame", R"("frame_id":{"type":"string"},"pose":)" + kPose); }
std::string sonar_schema() {
  return object_schema("cera.SonarRanges",
                       R"("scan":{"type":"integer"},"ranges_m":{"type":"array","items":{"type":["number","null"]},)"
                       R"("description":"transducers 0..7; null: no echo in the scan"}})");
}
std::string bumper_schema() {
  return object_schema("cera.BumperStates", R"("pressed":{"type":"array","items":{"type":"boolean"},)"
                                            R"("description":"panels 0..4 front, 5..9 rear"},"panel":{"type":"integer"}})");
}
std::string attention_schema() {
  return object_schema("cera.Attention",
                       R"("target":{"type":"object","properties":{"x":{"type":"number"},"y":{"type":"number"}}},)"
                       R"("reason":{"type":"string"},"kernel":{"type":"string"},"scale":{"type":["number","null"]},)"
                       R"("weights":{"type":"object"}})");
}
std::string state_schema() {
  return object_schema("cera.ModelState", R"("values":{"type":"object","additionalProperties":{"type":"number"}}})");
}
std::string winners_schema() {
  return object_schema("cera.Winners",
                       R"("winners":{"type":"array","items":{"type":"object","properties":{"id":{"type":"integer"},)"
                       R"("type":{"type":"string"},"activation":{"type":["number","null"]}}}}})");
}
std::string grid_schema() {
  return object_schema("foxglove.Grid",
                       R"("frame_id":{"type":"string"},"pose":)" + kPose +
                           R"(,"column_count":{"type":"integer"},"cell_size":{"type":"object","properties":{"x":{"type":"number"},"y":{"type":"number"}}},)"
                           R"("row_stride":{"type":"integer"},"cell_stride":{"type":"integer"},)"
                           R"("fields":{"type":"array","items":{"type":"object","properties":{"name":{"type":"string"},"offset":{"type":"integer"},"type":{"type":"integer"}}}},)"
                           R"("data":{"type":"string","contentEncoding":"base64"})");
}

json timestamp(TimeMs t) { return {{"sec", t / 1000}, {"nsec", (t % 1000) * 1000000}}; }

json pose_message(TimeMs t, const char* frame, const json& xyt) {
  const double theta = xyt.at(2).get<double>();
  return {{"timestamp", timestamp(t)},
          {"frame_id", frame},
          {"pose", {{"position", {{"x", xyt.at(0)}, {"y", xyt.at(1)}, {"z", 0.0}}},
                    {"orientation", {{"x", 0.0}, {"y", 0.0}, {"z", std::sin(theta / 2)}, {"w", std::cos(theta / 2)}}}}}};
}

std::string base64(const std::string& bytes) {
  static constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const std::uint32_t n = (static_cast<std::uint8_t>(bytes[i]) << 16) |
                            (i + 1 < bytes.size() ? static_cast<std::uint8_t>(bytes[i + 1]) << 8 : 0) |
                            (i + 2 < bytes.size() ? static_cast<std::uint8_t>(bytes[i + 2]) : 0);
    out += kAlphabet[(n >> 18) & 63];
    out += kAlphabet[(n >> 12) & 63];
    out += i + 1 < bytes.size() ? kAlphabet[(n >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? kAlphabet[n & 63] : '=';
  }
  return out;
}

// The map line's runs ("12u3f1o": unknown, free, occupied) as uint8 cells.
std::string map_bytes(const std::string& runs, std::size_t cells, TimeMs t) {
  std::string out;
  out.reserve(cells);
  std::size_t n = 0;
  for (const char c : runs) {
    if (c >= '0' && c <= '9') {
      n = n * 10 + static_cast<std::size_t>(c - '0');
      continue;
    }
    const bool known = c == 'f' || c == 'o' || c == 'u';
    const auto value = static_cast<char>(c == 'f' ? 0 : c == 'o' ? 100 : 255);
    if (!known || n == 0) throw std::invalid_argument("the map line at t = " + std::to_string(t) + " ms: expected runs like 12u3f1o");
    out.append(n, value);
    n = 0;
  }
  if (n != 0 || out.size() != cells) {
    throw std::invalid_argument("the map line at t = " + std::to_string(t) + " ms: its runs do not fill width x height cells");
  }
  return out;
}

struct Message {
  TimeMs t;
  std::uint16_t channel;
  std::string data;
};

class Exporter {
 public:
  explicit Exporter(mcap::Writer& w) : w_(w) {
    pose_ = w.add_schema("foxglove.PoseInFrame", "jsonschema", pose_schema());
    ground_truth_ = w.add_channel(pose_, "/robot/ground_truth_pose", "json");
    odometry_ = w.add_channel(pose_, "/robot/odometry_pose", "json");
    sonar_ = w.add_channel(w.add_schema("cera.SonarRanges", "jsonschema", sonar_schema()), "/robot/sonar", "json");
    bumpers_ = w.add_channel(w.add_schema("cera.BumperStates", "jsonschema", bumper_schema()), "/robot/bumpers", "json");
    attention_ = w.add_channel(w.add_schema("cera.Attention", "jsonschema", attention_schema()), "/core/attention", "json");
    state_ = w.add_channel(w.add_schema("cera.ModelState", "jsonschema", state_schema()), "/core/model_state", "json");
    winners_schema_ = w.add_schema("cera.Winners", "jsonschema", winners_schema());
    map_ = w.add_channel(w.add_schema("foxglove.Grid", "jsonschema", grid_schema()), "/map", "json");
    topics_ = {{ground_truth_, "/robot/ground_truth_pose"}, {odometry_, "/robot/odometry_pose"}, {sonar_, "/robot/sonar"},
               {bumpers_, "/robot/bumpers"}, {attention_, "/core/attention"}, {state_, "/core/model_state"}, {map_, "/map"}};
  }

  void line(std::string_view text, const LineHead& h) {
    if (h.ev == "post") return post(text, h);
    if (h.ev == "win") return win(text, h);
    if (h.ws == "episode" && (h.ev == "ground_truth" || h.ev == "map")) return episode(text, h);
    if (h.ws == "core") return core(text, h);
    if (h.ws == "mission" && h.ev == "context" && pending_attention_) return context(text, h);
  }

  std::map<std::string, std::uint64_t> finish() {
    end_scan();
    if (pending_attention_) emit(pending_attention_->first, attention_, pending_attention_->second);
    std::stable_sort(messages_.begin(), messages_.end(), [](const Message& a, const Message& b) { return a.t < b.t; });
    std::map<std::string, std::uint64_t> counts;
    for (const auto& [channel, topic] : topics_) counts[topic] = 0;
    for (const Message& m : messages_) {
      w_.write(m.channel, static_cast<std::uint64_t>(m.t) * 1000000u, m.data);
      ++counts[topics_.at(m.channel)];
    }
    return counts;
  }

 private:
  void emit(TimeMs t, std::uint16_t channel, const json& message) { messages_.push_back({t, channel, message.dump()}); }

  static json parse(std::string_view text, const LineHead& h) {
    json j = json::parse(text, nullptr, false);
    if (j.is_discarded()) throw std::invalid_argument("a " + std::string(h.ev) + " line at t = " + std::to_string(h.t) + " ms: expected JSON");
    return j;
  }

  void post(std::string_view text, const LineHead& h) {
    const std::string_view type = tracing::item_type(text, h);
    if (h.id) types_.emplace(*h.id, std::string(type));
    if (h.ws != "physical" || !type.starts_with("raw_")) return;
    const json j = parse(text, h);
    const json& d = j.at("data");
    if (type == "raw_odometry") {
      emit(d.at("time").get<TimeMs>(), odometry_, pose_message(d.at("time").get<TimeMs>(), "odom", d.at("pose")));
    } else if (type == "raw_sonar_echo") {
      const std::uint64_t scan = d.at("scan").get<std::uint64_t>();
      if (scan_ && *scan_ != scan) end_scan();
      scan_ = scan;
      scan_time_ = d.at("time").get<TimeMs>();
      const int i = d.at("transducer").get<int>();
      if (i >= 0 && i < kSonars) ranges_[static_cast<std::size_t>(i)] = d.at("range");
    } else if (type == "raw_bumper_contact") {
      const int panel = d.at("panel").get<int>();
      if (panel < 0 || panel >= kBumperPanels) return;
      pressed_[static_cast<std::size_t>(panel)] = d.at("pressed").get<bool>();
      const TimeMs t = d.at("time").get<TimeMs>();
      emit(t, bumpers_, {{"timestamp", timestamp(t)}, {"pressed", pressed_}, {"panel", panel}});
    }
  }

  void end_scan() {
    if (!scan_) return;
    emit(scan_time_, sonar_, {{"timestamp", timestamp(scan_time_)}, {"scan", *scan_}, {"ranges_m", ranges_}});
    scan_.reset();
    ranges_.fill(nullptr);
  }

  void win(std::string_view text, const LineHead& h) {
    const json j = parse(text, h);
    json winners = json::array();
    for (const json& w : j.at("winners")) {
      const std::uint64_t id = w.at(0).get<std::uint64_t>();
      const auto type = types_.find(id);
      winners.push_back({{"id", id}, {"type", type == types_.end() ? "" : type->second}, {"activation", w.at(1)}});
    }
    emit(h.t, winners_channel(std::string(h.ws)), {{"timestamp", timestamp(h.t)}, {"winners", winners}});
  }

  std::uint16_t winners_channel(const std::string& ws) {
    const auto it = winner_channels_.find(ws);
    if (it != winner_channels_.end()) return it->second;
    const std::string topic = "/workspace/" + ws + "/winners";
    const std::uint16_t c = w_.add_channel(winners_schema_, topic, "json");
    topics_[c] = topic;
    return winner_channels_[ws] = c;
  }

  void episode(std::string_view text, const LineHead& h) {
    const json j = parse(text, h);
    if (h.ev == "ground_truth") return emit(h.t, ground_truth_, pose_message(h.t, "world", j.at("pose")));
    const int width = j.at("width").get<int>(), height = j.at("height").get<int>();
    const double r = j.at("resolution").get<double>();
    const std::string cells = map_bytes(j.at("cells").get<std::string>(), static_cast<std::size_t>(width) * height, h.t);
    emit(h.t, map_,
         {{"timestamp", timestamp(h.t)},
          {"frame_id", "odom"},
          {"pose", {{"position", {{"x", j.at("origin").at(0)}, {"y", j.at("origin").at(1)}, {"z", 0.0}}},
                    {"orientation", {{"x", 0.0}, {"y", 0.0}, {"z", 0.0}, {"w", 1.0}}}}},
          {"column_count", width},
          {"cell_size", {{"x", r}, {"y", r}}},
          {"row_stride", width},
          {"cell_stride", 1},
          {"fields", json::array({{{"name", "occupancy"}, {"offset", 0}, {"type", 1}}})},  // 1: uint8
          {"data", base64(cells)}});
  }

  void core(std::string_view text, const LineHead& h) {
    const json j = parse(text, h);
    if (const auto s = j.find("state"); s != j.end()) emit(h.t, state_, {{"timestamp", timestamp(h.t)}, {"values", *s}});
    if (h.ev != "attention") return;
    if (pending_attention_) emit(pending_attention_->first, attention_, pending_attention_->second);
    const json& target = j.at("target");
    pending_attention_.emplace(h.t, json{{"timestamp", timestamp(h.t)},
                                         {"target", {{"x", target.at(0)}, {"y", target.at(1)}}},
                                         {"reason", j.value("reason", "")},
                                         {"kernel", ""},
                                         {"scale", nullptr},
                                         {"weights", json::object()}});
  }

  // The mission workspace's context command after an attention line: its kernel.
  void context(std::string_view text, const LineHead& h) {
    const json j = parse(text, h);
    json& a = pending_attention_->second;
    a["kernel"] = j.value("kernel", "");
    a["scale"] = j.value("scale", json(nullptr));
    a["weights"] = j.value("weights", json::object());
    emit(pending_attention_->first, attention_, a);
    pending_attention_.reset();
  }

  mcap::Writer& w_;
  std::uint16_t pose_ = 0, winners_schema_ = 0;
  std::uint16_t ground_truth_ = 0, odometry_ = 0, sonar_ = 0, bumpers_ = 0, attention_ = 0, state_ = 0, map_ = 0;
  std::map<std::uint16_t, std::string> topics_;
  std::map<std::string, std::uint16_t> winner_channels_;
  std::unordered_map<std::uint64_t, std::string> types_;
  std::optional<std::uint64_t> scan_;
  TimeMs scan_time_ = 0;
  std::array<json, kSonars> ranges_{};
  std::array<bool, kBumperPanels> pressed_{};
  std::optional<std::pair<TimeMs, json>> pending_attention_;
  std::vector<Message> messages_;
};

}  // namespace

std::map<std::string, std::uint64_t> export_mcap(const std::filesystem::path& episode_dir, const std::filesystem::path& out) {
  const tracing::TraceReader trace(episode_dir);
  const std::filesystem::path temp = temporary_path(out);
  std::map<std::string, std::uint64_t> counts;
  try {
    mcap::Writer writer(temp, "cera-cranium", 256u << 10);  // chunks a reader can seek among
    Exporter exporter(writer);
    detail::scan_whole_trace(trace, [&](std::string_view line, const LineHead& h) { exporter.line(line, h); });
    counts = exporter.finish();
    writer.close();
  } catch (...) {
    std::error_code ec;
    std::filesystem::remove(temp, ec);
    throw;
  }
  commit_file(out);
  return counts;
}

}  // namespace experiments

#include "tracing/item_post.hpp"

#include <charconv>
#include <cstdint>
#include <limits>

#include <nlohmann/json.hpp>

namespace tracing {

namespace {

// A post line's documented fields read without building a JSON document: the top-level keys are
// walked and every other value is skipped, checked against JSON's grammar on the way. The reader
// takes only the plain lines the trace writer makes (ASCII strings without escapes, numbers,
// literals, nesting below kMaxDepth); for anything else it answers nullopt and parse_post falls
// back to nlohmann's parser, so that the fields, and the errors, are exactly that parser's.
class FastPost {
 public:
  // `to_data`: stop at the "data" key, which the trace writer puts last (parse_post_fields).
  explicit FastPost(std::string_view line, bool to_data = false) : s_(line), to_data_(to_data) {}

  std::optional<ItemPost> read(const LineHead& head) {
    ItemPost p;
    p.t = head.t;
    p.workspace = std::string(head.ws);
    bool id = false, type = false, by = false, activation = false, signal = false, from = false, j = false;
    space();
    if (!eat('{')) return std::nullopt;
    space();
    if (peek() == '}') return std::nullopt;  // not a post line with fields
    while (true) {
      std::string_view key;
      space();
      if (!string(key)) return std::nullopt;
      space();
      if (!eat(':')) return std::nullopt;
      space();
      if (to_data_ && key == "data") break;
      bool ok = true;
      if (key == "id") ok = !std::exchange(id, true) && unsigned_integer(p.id);
      else if (key == "type") ok = !std::exchange(type, true) && owned_string(p.type);
      else if (key == "by") ok = !std::exchange(by, true) && owned_string(p.by);
      else if (key == "activation") ok = !std::exchange(activation, true) && number_or_zero(p.activation);
      else if (key == "signal") ok = !std::exchange(signal, true) && owned_string(p.signal);
      else if (key == "from") ok = !std::exchange(from, true) && id_list(p.from);
      else if (key == "j") ok = !std::exchange(j, true) && referents(p.j);
      else ok = skip_value(0);
      if (!ok) return std::nullopt;
      space();
      if (eat(',')) continue;
      if (eat('}')) break;
      return std::nullopt;
    }
    space();
    if (!to_data_ && at_ != s_.size()) return std::nullopt;
    // a missing field is the fallback's error to report
    if (!id || !type || !by || !activation || !from || !j) return std::nullopt;
    return p;
  }

 private:
  static constexpr int kMaxDepth = 64;

  char peek() const { return at_ < s_.size() ? s_[at_] : '\0'; }
  bool eat(char c) {
    if (peek() != c) return false;
    ++at_;
    return true;
  }
  void space() {
    while (at_ < s_.size() && (s_[at_] == ' ' || s_[at_] == '\t' || s_[at_] == '\n' || s_[at_] == '\r')) ++at_;
  }

  // A string of printable ASCII without escapes.
  bool string(std::string_view& out) {
    if (!eat('"')) return false;
    const std::size_t begin = at_;
    while (at_ < s_.size()) {
      const auto c = static_cast<unsigned char>(s_[at_]);
      if (c == '"') {
        out = s_.substr(begin, at_ - begin);
        ++at_;
        return true;
      }
      if (c == '\\' || c < 0x20 || c >= 0x80) return false;
      ++at_;
    }
    return false;
  }
  bool owned_string(std::string& out) {
    std::string_view v;
    if (!string(v)) return false;
    out = std::string(v);
    return true;
  }

  // A number token by JSON's grammar; `integer` tells whether it has no fraction or exponent.
  bool number_token(std::string_view& token, bool& integer) {
    const std::size_t begin = at_;
    eat('-');
    if (eat('0')) {
    } else if (peek() >= '1' && peek() <= '9') {
      while (peek() >= '0' && peek() <= '9') ++at_;
    } else {
      return false;
    }
    integer = true;
    if (eat('.')) {
      integer = false;
      if (!(peek() >= '0' && peek() <= '9')) return false;
      while (peek() >= '0' && peek() <= '9') ++at_;
    }
    if (peek() == 'e' || peek() == 'E') {
      integer = false;
      ++at_;
      if (peek() == '+' || peek() == '-') ++at_;
      if (!(peek() >= '0' && peek() <= '9')) return false;
      while (peek() >= '0' && peek() <= '9') ++at_;
    }
    token = s_.substr(begin, at_ - begin);
    return true;
  }

  bool unsigned_integer(std::uint64_t& out) {
    std::string_view token;
    bool integer = false;
    if (!number_token(token, integer) || !integer || token.front() == '-') return false;
    const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), out);
    return ec == std::errc() && end == token.data() + token.size();
  }

  // A number as nlohmann stores it and get<double>() reads it: an integer that fits 64 bits
  // converted from the integer (so "-0" is 0.0), anything else as the nearest double.
  bool number(double& out) {
    std::string_view token;
    bool integer = false;
    if (!number_token(token, integer)) return false;
    const char* first = token.data();
    const char* last = token.data() + token.size();
    if (integer) {
      if (token.front() == '-') {
        std::int64_t v = 0;
        const auto [end, ec] = std::from_chars(first, last, v);
        if (ec != std::errc() || end != last) return false;
        out = static_cast<double>(v);
      } else {
        std::uint64_t v = 0;
        const auto [end, ec] = std::from_chars(first, last, v);
        if (ec != std::errc() || end != last) return false;
        out = static_cast<double>(v);
      }
      return true;
    }
    const auto [end, ec] = std::from_chars(first, last, out);
    return ec == std::errc() && end == last;  // out of range: nlohmann's own answer
  }

  bool literal(std::string_view word) {
    if (s_.substr(at_, word.size()) != word) return false;
    at_ += word.size();
    return true;
  }

  // activation: a number, or 0 for any other (plain) value
  bool number_or_zero(double& out) {
    const char c = peek();
    if (c == '-' || (c >= '0' && c <= '9')) return number(out);
    out = 0.0;
    return skip_value(0);
  }

  // [e, e, ...]: `element` reads each (from its first character).
  template <class Element>
  bool array(Element&& element) {
    if (!eat('[')) return false;
    space();
    if (eat(']')) return true;
    while (true) {
      space();
      if (!element()) return false;
      space();
      if (eat(',')) continue;
      return eat(']');
    }
  }

  bool id_list(std::vector<std::uint64_t>& out) {
    return array([&] {
      std::uint64_t id = 0;
      if (!unsigned_integer(id)) return false;
      out.push_back(id);
      return true;
    });
  }

  // [[x, y, z], ...]: each referent's first three numbers (shorter ones padded with zeros)
  bool referents(std::vector<std::array<double, 3>>& out) {
    return array([&] {
      std::array<double, 3> r{};
      std::size_t k = 0;
      const bool ok = array([&] {
        double v = 0.0;
        if (!number(v)) return false;
        if (k < 3) r[k] = v;
        ++k;
        return true;
      });
      if (ok) out.push_back(r);
      return ok;
    });
  }

  bool skip_value(int depth) {
    if (depth > kMaxDepth) return false;
    const char c = peek();
    if (c == '"') {
      std::string_view ignored;
      return string(ignored);
    }
    if (c == '-' || (c >= '0' && c <= '9')) {
      double ignored = 0.0;
      return number(ignored);
    }
    if (c == 't') return literal("true");
    if (c == 'f') return literal("false");
    if (c == 'n') return literal("null");
    if (c == '[') return array([&] { return skip_value(depth + 1); });
    if (c == '{') {
      ++at_;
      space();
      if (eat('}')) return true;
      while (true) {
        space();
        std::string_view key;
        if (!string(key)) return false;
        space();
        if (!eat(':')) return false;
        space();
        if (!skip_value(depth + 1)) return false;
        space();
        if (eat(',')) continue;
        return eat('}');
      }
    }
    return false;
  }

  std::string_view s_;
  bool to_data_ = false;
  std::size_t at_ = 0;
};

}  // namespace

namespace detail {
namespace {

ItemPost read_with_nlohmann(std::string_view line, const LineHead& head) {
  using nlohmann::json;
  ItemPost p;
  p.t = head.t;
  p.workspace = std::string(head.ws);
  p.id = head.id.value_or(0);
  try {
    const json j = json::parse(line);
    p.id = j.at("id").get<std::uint64_t>();
    p.type = j.at("type").get<std::string>();
    p.by = j.at("by").get<std::string>();
    p.activation = j.at("activation").is_number() ? j.at("activation").get<double>() : 0.0;
    if (const auto s = j.find("signal"); s != j.end()) p.signal = s->get<std::string>();
    for (const json& f : j.at("from")) p.from.push_back(f.get<std::uint64_t>());
    for (const json& r : j.at("j")) {
      std::array<double, 3> ref{};
      for (std::size_t k = 0; k < 3 && k < r.size(); ++k) ref[k] = r.at(k).is_number() ? r.at(k).get<double>() : 0.0;
      p.j.push_back(ref);
    }
  } catch (const json::exception& e) {
    throw TraceError("the post of item " + std::to_string(p.id) + " at t = " + std::to_string(p.t) +
                     " ms: expected the documented fields (" + e.what() + ")");
  }
  return p;
}

}  // namespace

std::optional<ItemPost> parse_post_json(std::string_view line) {
  const std::optional<LineHead> head = read_head(line);
  if (!head || head->ev != "post") return std::nullopt;
  return read_with_nlohmann(line, *head);
}

}  // namespace detail

std::optional<ItemPost> parse_post(std::string_view line) {
  const std::optional<LineHead> head = read_head(line);
  if (!head || head->ev != "post") return std::nullopt;
  if (std::optional<ItemPost> fast = FastPost(line).read(*head)) return fast;
  return detail::read_with_nlohmann(line, *head);  // nlohmann's reading of the fields, and its errors
}

std::optional<ItemPost> parse_post_fields(std::string_view line) {
  const std::optional<LineHead> head = read_head(line);
  if (!head || head->ev != "post") return std::nullopt;
  if (std::optional<ItemPost> fast = FastPost(line, true).read(*head)) return fast;
  return parse_post(line);
}

std::optional<ItemPost> read_post(const TraceReader& trace, std::uint64_t id) {
  const std::optional<std::string> line = trace.find_post(id);
  if (!line) return std::nullopt;
  try {
    return parse_post(*line);
  } catch (const TraceError& e) {
    throw TraceError(trace.trace_path().string() + ": " + e.what());
  }
}

std::unordered_map<std::uint64_t, ItemPost> read_posts(const TraceReader& trace, std::span<const std::uint64_t> ids) {
  std::unordered_map<std::uint64_t, ItemPost> posts;
  for (auto& [id, line] : trace.find_posts(ids)) {
    try {
      if (std::optional<ItemPost> p = parse_post(line)) posts.emplace(id, std::move(*p));
    } catch (const TraceError& e) {
      throw TraceError(trace.trace_path().string() + ": " + e.what());
    }
  }
  return posts;
}

}  // namespace tracing

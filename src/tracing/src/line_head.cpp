#include "tracing/line_head.hpp"

#include <charconv>

namespace tracing {

namespace {

// Reads `prefix` then a number at `at`; moves `at` past them.
template <class Number>
bool number_after(std::string_view line, std::size_t& at, std::string_view prefix, Number& out) {
  if (line.substr(at, prefix.size()) != prefix) return false;
  const char* begin = line.data() + at + prefix.size();
  const auto [end, ec] = std::from_chars(begin, line.data() + line.size(), out);
  if (ec != std::errc()) return false;
  at = static_cast<std::size_t>(end - line.data());
  return true;
}

// Reads `prefix` then a string up to its closing quote (trace names hold no escapes).
bool string_after(std::string_view line, std::size_t& at, std::string_view prefix, std::string_view& out) {
  if (line.substr(at, prefix.size()) != prefix) return false;
  const std::size_t begin = at + prefix.size();
  const std::size_t end = line.find('"', begin);
  if (end == std::string_view::npos) return false;
  out = line.substr(begin, end - begin);
  at = end + 1;
  return true;
}

}  // namespace

std::optional<LineHead> read_head(std::string_view line) {
  LineHead h;
  std::size_t at = 0;
  if (!number_after(line, at, "{\"t\":", h.t)) return std::nullopt;
  if (!string_after(line, at, ",\"ws\":\"", h.ws)) return std::nullopt;
  if (!string_after(line, at, ",\"ev\":\"", h.ev)) return std::nullopt;
  std::uint64_t id = 0;
  if (h.ev == "post" && number_after(line, at, ",\"id\":", id)) h.id = id;
  return h;
}

}  // namespace tracing

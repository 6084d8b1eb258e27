#include "tracing/line_head.hpp"

#include <cstring>
#include <limits>

namespace tracing {

namespace {

// Every line goes through here on the tracing thread (a million in the default episode): the
// prefixes are compared with memcmp and the numbers read digit by digit, as std::from_chars
// reads them (an optional '-' for a signed number, at least one digit, nothing out of range).
bool skip_prefix(std::string_view line, std::size_t& at, std::string_view prefix) {
  if (line.size() - at < prefix.size() || std::memcmp(line.data() + at, prefix.data(), prefix.size()) != 0) {
    return false;
  }
  at += prefix.size();
  return true;
}

bool is_digit(char c) { return c >= '0' && c <= '9'; }

// The digits at `at` as an unsigned magnitude; false when there are none or they overflow.
bool read_digits(std::string_view line, std::size_t& at, std::uint64_t& out) {
  const std::size_t begin = at;
  std::uint64_t v = 0;
  while (at < line.size() && is_digit(line[at])) {
    if (__builtin_mul_overflow(v, std::uint64_t{10}, &v) ||
        __builtin_add_overflow(v, static_cast<std::uint64_t>(line[at] - '0'), &v)) {
      return false;
    }
    ++at;
  }
  if (at == begin) return false;
  out = v;
  return true;
}

// Reads `prefix` then a number at `at`; moves `at` past them.
bool number_after(std::string_view line, std::size_t& at, std::string_view prefix, std::uint64_t& out) {
  std::size_t p = at;
  if (!skip_prefix(line, p, prefix) || !read_digits(line, p, out)) return false;
  at = p;
  return true;
}

bool number_after(std::string_view line, std::size_t& at, std::string_view prefix, std::int64_t& out) {
  std::size_t p = at;
  if (!skip_prefix(line, p, prefix)) return false;
  const bool negative = p < line.size() && line[p] == '-';
  if (negative) ++p;
  std::uint64_t magnitude = 0;
  if (!read_digits(line, p, magnitude)) return false;
  constexpr auto kMax = static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max());
  if (magnitude > kMax + (negative ? 1 : 0)) return false;
  out = negative ? static_cast<std::int64_t>(0 - magnitude) : static_cast<std::int64_t>(magnitude);
  at = p;
  return true;
}

// Reads `prefix` then a string up to its closing quote (trace names hold no escapes).
bool string_after(std::string_view line, std::size_t& at, std::string_view prefix, std::string_view& out) {
  std::size_t begin = at;
  if (!skip_prefix(line, begin, prefix)) return false;
  const void* quote = std::memchr(line.data() + begin, '"', line.size() - begin);
  if (quote == nullptr) return false;
  const std::size_t end = static_cast<std::size_t>(static_cast<const char*>(quote) - line.data());
  out = line.substr(begin, end - begin);
  at = end + 1;
  return true;
}

}  // namespace

std::optional<LineHead> read_head(std::string_view line) {
  LineHead h;
  std::size_t at = 0;
  static_assert(sizeof(TimeMs) == sizeof(std::int64_t) && std::numeric_limits<TimeMs>::is_signed);
  std::int64_t t = 0;
  if (!number_after(line, at, "{\"t\":", t)) return std::nullopt;
  h.t = t;
  if (!string_after(line, at, ",\"ws\":\"", h.ws)) return std::nullopt;
  if (!string_after(line, at, ",\"ev\":\"", h.ev)) return std::nullopt;
  std::uint64_t id = 0;
  if (h.ev == "post" && number_after(line, at, ",\"id\":", id)) h.id = id;
  return h;
}

}  // namespace tracing

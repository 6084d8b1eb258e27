#include "cranium/json_writer.hpp"

#include <stdexcept>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>

namespace cranium {

namespace {

template <class Number>
void append_number(std::string& out, Number n) {
  char buf[32];
  const auto result = std::to_chars(buf, buf + sizeof buf, n);  // shortest round-trip form
  out.append(buf, result.ptr);
}

inline bool needs_escape(char c) {
  const auto u = static_cast<unsigned char>(c);
  return u < 0x20 || c == '"' || c == '\\';
}

// Whether some byte of w needs escaping: is below 0x20 or equals '"' or '\\' (the exact
// "has a byte less than n" and "has a zero byte" word tests).
bool word_needs_escape(std::uint64_t w) {
  constexpr std::uint64_t kOnes = 0x0101010101010101ull;
  constexpr std::uint64_t kHigh = 0x8080808080808080ull;
  const std::uint64_t quote = w ^ (kOnes * '"');
  const std::uint64_t backslash = w ^ (kOnes * '\\');
  return ((((w - kOnes * 0x20) & ~w) | ((quote - kOnes) & ~quote) | ((backslash - kOnes) & ~backslash)) & kHigh) != 0;
}

// Index of the first character of s that needs escaping, or s.size(). Eight characters at a
// time, the last eight (overlapping the word before) for the tail, or the first and last four
// under eight; one at a time under four and in the word that has one.
std::size_t first_escape(std::string_view s) {
  const char* p = s.data();
  const std::size_t n = s.size();
  std::size_t i = 0;
  if (n < 8) {
    if (n >= 4) {  // the first four and the last four, overlapping, as one word
      std::uint32_t head, tail;
      std::memcpy(&head, p, sizeof head);
      std::memcpy(&tail, p + n - 4, sizeof tail);
      if (!word_needs_escape(head | (std::uint64_t{tail} << 32))) return n;
    }
  } else {
    std::uint64_t w;
    for (; i + 8 <= n; i += 8) {
      std::memcpy(&w, p + i, sizeof w);
      if (word_needs_escape(w)) break;
    }
    if (i + 8 > n) {
      if (i == n) return n;
      std::memcpy(&w, p + n - 8, sizeof w);
      if (!word_needs_escape(w)) return n;
      i = n - 8;
    }
  }
  for (; i < n; ++i)
    if (needs_escape(p[i])) return i;
  return n;
}

void append_escaped(std::string& out, char c) {
  static constexpr char kHex[] = "0123456789abcdef";
  switch (c) {
    case '"': out += "\\\""; break;
    case '\\': out += "\\\\"; break;
    case '\b': out += "\\b"; break;
    case '\f': out += "\\f"; break;
    case '\n': out += "\\n"; break;
    case '\r': out += "\\r"; break;
    case '\t': out += "\\t"; break;
    default: {
      const auto u = static_cast<unsigned char>(c);
      const char code[6] = {'\\', 'u', '0', '0', kHex[u >> 4], kHex[u & 0xf]};
      out.append(code, sizeof code);
    }
  }
}

// Trace strings (names, types) almost never need escaping: copy runs of plain characters
// in one append each. UTF-8 passes through unchanged. `before` and `after` (0: none) are
// characters written around the string (the comma before a key or value, the colon after a
// key): a short plain string (every key, most values) and those go in with one append, as a
// trace line has a dozen of them.
void append_string(std::string& out, std::string_view s, char before = 0, char after = 0) {
  constexpr std::size_t kShort = 64;
  const std::size_t first = first_escape(s);
  if (s.size() <= kShort && first == s.size()) {
    char buf[kShort + 4];
    std::size_t n = 0;
    if (before != 0) buf[n++] = before;
    buf[n++] = '"';
    std::memcpy(buf + n, s.data(), s.size());
    n += s.size();
    buf[n++] = '"';
    if (after != 0) buf[n++] = after;
    out.append(buf, n);
    return;
  }
  if (before != 0) out += before;
  out += '"';
  std::size_t plain = 0;
  for (std::size_t i = first; i < s.size();) {
    out.append(s.data() + plain, i - plain);
    append_escaped(out, s[i]);
    plain = i + 1;
    i = plain + first_escape(s.substr(plain));
  }
  out.append(s.data() + plain, s.size() - plain);
  out += '"';
  if (after != 0) out += after;
}

}  // namespace

void JsonWriter::comma() {
  if (need_comma_) out_ += ',';
}

JsonWriter& JsonWriter::begin_object() {
  comma();
  out_ += '{';
  need_comma_ = false;
  return *this;
}

JsonWriter& JsonWriter::end_object() {
  out_ += '}';
  need_comma_ = true;
  return *this;
}

JsonWriter& JsonWriter::begin_array() {
  comma();
  out_ += '[';
  need_comma_ = false;
  return *this;
}

JsonWriter& JsonWriter::end_array() {
  out_ += ']';
  need_comma_ = true;
  return *this;
}

JsonWriter& JsonWriter::key(std::string_view k) {
  append_string(out_, k, need_comma_ ? ',' : 0, ':');
  need_comma_ = false;
  return *this;
}

JsonWriter& JsonWriter::value(std::string_view s) {
  append_string(out_, s, need_comma_ ? ',' : 0);
  need_comma_ = true;
  return *this;
}

namespace {

// A double that is exactly the nearest double to a decimal with at most 3 fraction digits
// and at most 5 significant digits in all (0, 0.5, 12.25, 400, -3): std::to_chars's shortest
// form of it is those digits in fixed notation, written here without its digit search.
// Returns false for every other double (then to_chars writes it). json_writer_test compares
// this with to_chars for every double it accepts.
bool append_short_decimal(std::string& out, double d) {
  static constexpr double kScale[] = {1.0, 10.0, 100.0, 1000.0};
  const double a = std::fabs(d);
  if (!(a < 1e5)) return false;  // also NaN
  for (int k = 0; k < 4; ++k) {
    const double m = a * kScale[k];
    if (!(m < 1e5)) return false;
    auto digits = static_cast<std::uint32_t>(m);
    if (static_cast<double>(digits) != m || static_cast<double>(digits) / kScale[k] != a) continue;
    int places = k;
    while (places > 0 && digits % 10 == 0) {
      digits /= 10;
      --places;
    }
    char buf[16];
    char* end = buf + sizeof buf;
    char* p = end;
    for (int i = 0; i < places; ++i, digits /= 10) *--p = static_cast<char>('0' + digits % 10);
    if (places > 0) *--p = '.';
    do {
      *--p = static_cast<char>('0' + digits % 10);
      digits /= 10;
    } while (digits != 0);
    if (std::signbit(d)) *--p = '-';
    out.append(p, end);
    return true;
  }
  return false;
}

}  // namespace

JsonWriter& JsonWriter::value(double d) {
  comma();
  if (!std::isfinite(d)) out_ += "null";  // JSON has no NaN or infinity
  else if (!append_short_decimal(out_, d)) append_number(out_, d);
  need_comma_ = true;
  return *this;
}

JsonWriter& JsonWriter::decimal(double d, int places) {
  static constexpr std::int64_t kPowers[] = {1, 10, 100, 1000, 10000, 100000, 1000000, 10000000, 100000000, 1000000000};
  if (places < 0 || places > 9) throw std::invalid_argument("JsonWriter::decimal: places must be 0..9");
  const std::int64_t scale = kPowers[places];
  if (!std::isfinite(d) || std::fabs(d) >= 9e18 / static_cast<double>(scale)) return value(d);
  comma();
  std::int64_t n = std::llround(d * static_cast<double>(scale));
  if (n < 0) {
    out_ += '-';
    n = -n;
  }
  append_number(out_, n / scale);
  std::int64_t fraction = n % scale;
  if (fraction != 0) {
    int digits = places;
    while (fraction % 10 == 0) {
      fraction /= 10;
      --digits;
    }
    char buf[10];
    for (int i = digits - 1; i >= 0; --i, fraction /= 10) buf[i] = static_cast<char>('0' + fraction % 10);
    out_ += '.';
    out_.append(buf, static_cast<std::size_t>(digits));
  }
  need_comma_ = true;
  return *this;
}

JsonWriter& JsonWriter::value(std::int64_t i) {
  comma();
  append_number(out_, i);
  need_comma_ = true;
  return *this;
}

JsonWriter& JsonWriter::value(std::uint64_t u) {
  comma();
  append_number(out_, u);
  need_comma_ = true;
  return *this;
}

JsonWriter& JsonWriter::value(bool b) {
  comma();
  out_ += b ? "true" : "false";
  need_comma_ = true;
  return *this;
}

JsonWriter& JsonWriter::null() {
  comma();
  out_ += "null";
  need_comma_ = true;
  return *this;
}

JsonWriter& JsonWriter::values(std::span<const double> ds) {
  begin_array();
  for (const double d : ds) value(d);
  return end_array();
}

void JsonWriter::clear() {
  out_.clear();
  need_comma_ = false;
}

}  // namespace cranium

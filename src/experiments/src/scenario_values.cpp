#include "scenario_values.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <stdexcept>
#include <system_error>

namespace experiments::detail {

namespace {

std::string_view trimmed(std::string_view s) {
  const auto space = [](char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; };
  while (!s.empty() && space(s.front())) s.remove_prefix(1);
  while (!s.empty() && space(s.back())) s.remove_suffix(1);
  return s;
}

[[noreturn]] void expected(const std::string& what, std::string_view text) {
  throw std::invalid_argument("expected " + what + ", got '" + std::string(text) + "'");
}

template <class T>
std::optional<T> read_whole(std::string_view text) {
  const std::string_view t = trimmed(text);
  T value{};
  const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), value);
  if (t.empty() || ec != std::errc() || end != t.data() + t.size()) return std::nullopt;
  return value;
}

}  // namespace

// Bounds as people write them: 10000000, not 1e+07.
std::string bound(double v) {
  if (v == std::floor(v) && std::abs(v) < 1e15) return std::to_string(static_cast<long long>(v));
  return format_number(v);
}

bool NumberRange::contains(double v) const {
  if (lo && (lo_open ? !(v > *lo) : !(v >= *lo))) return false;
  if (hi && (hi_open ? !(v < *hi) : !(v <= *hi))) return false;
  return true;
}

std::string NumberRange::describe() const {
  if (lo && hi) {
    return "a number in " + std::string(lo_open ? "(" : "[") + bound(*lo) + ", " + bound(*hi) + (hi_open ? ")" : "]");
  }
  if (lo) return "a number " + std::string(lo_open ? "> " : ">= ") + bound(*lo);
  if (hi) return "a number " + std::string(hi_open ? "< " : "<= ") + bound(*hi);
  return "a number";
}

double parse_number(std::string_view text, const NumberRange& range) {
  const std::optional<double> v = read_whole<double>(text);
  if (!v || !std::isfinite(*v) || !range.contains(*v)) expected(range.describe(), text);
  return *v;
}

std::int64_t parse_integer(std::string_view text, std::int64_t lo, std::int64_t hi) {
  const std::optional<std::int64_t> v = read_whole<std::int64_t>(text);
  if (!v || *v < lo || *v > hi) {
    if (hi == std::numeric_limits<std::int64_t>::max()) expected("an integer >= " + std::to_string(lo), text);
    expected("an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]", text);
  }
  return *v;
}

std::uint64_t parse_unsigned(std::string_view text) {
  const std::optional<std::uint64_t> v = read_whole<std::uint64_t>(text);
  if (!v) expected("a non-negative integer below 2^64", text);
  return *v;
}

bool parse_bool(std::string_view text) {
  const std::string_view t = trimmed(text);
  if (t == "true") return true;
  if (t == "false") return false;
  expected("true or false", text);
}

std::vector<int> parse_index_list(std::string_view text, int count, std::string_view what) {
  std::vector<int> out;
  if (trimmed(text) == "none") return out;  // an empty list in words (a sweep's value cannot be empty)
  std::string_view rest = text;
  const std::string expectation =
      std::string(what) + " indexes 0.." + std::to_string(count - 1) + " separated by spaces, each once";
  while (true) {
    const std::size_t start = rest.find_first_not_of(" \t\r\n");
    if (start == std::string_view::npos) break;
    rest.remove_prefix(start);
    const std::size_t end = std::min(rest.find_first_of(" \t\r\n"), rest.size());
    const std::optional<int> v = read_whole<int>(rest.substr(0, end));
    if (!v || *v < 0 || *v >= count || std::find(out.begin(), out.end(), *v) != out.end()) {
      expected(expectation, text);
    }
    out.push_back(*v);
    rest.remove_prefix(end);
  }
  return out;
}

std::size_t parse_choice(std::string_view text, const std::vector<std::string_view>& names) {
  const std::string_view t = trimmed(text);
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i] == t) return i;
  }
  std::string list;
  for (std::size_t i = 0; i < names.size(); ++i) {
    list += (i == 0 ? "" : i + 1 == names.size() ? " or " : ", ") + std::string(names[i]);
  }
  expected(list, text);
}

std::string format_number(double value) {
  char buffer[64];
  const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, value);
  if (ec != std::errc()) throw std::logic_error("format_number: no room");
  return std::string(buffer, end);
}

std::string format_index_list(const std::vector<int>& indexes) {
  std::string out;
  for (int i : indexes) out += (out.empty() ? "" : " ") + std::to_string(i);
  return out;
}

std::filesystem::path existing_file(const std::filesystem::path& path) {
  std::error_code error;
  const std::filesystem::path canonical = std::filesystem::weakly_canonical(path, error);
  const std::filesystem::file_status status = error ? std::filesystem::file_status() : std::filesystem::status(canonical, error);
  const bool missing = !error || error == std::errc::no_such_file_or_directory || error == std::errc::not_a_directory;
  if (!missing) throw std::invalid_argument("cannot use the path '" + path.string() + "': " + error.message());
  const std::string shown = (canonical.empty() ? path : canonical).string();
  if (std::filesystem::is_directory(status)) throw std::invalid_argument("'" + shown + "' is a folder, not a file");
  if (std::filesystem::exists(status) && !std::filesystem::is_regular_file(status)) {
    throw std::invalid_argument("'" + shown + "' is not a regular file (a device, a FIFO or a socket)");
  }
  if (!std::filesystem::is_regular_file(status)) throw std::invalid_argument("no such file '" + shown + "'");
  return canonical;
}

std::string xml_escaped(std::string_view text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

}  // namespace experiments::detail

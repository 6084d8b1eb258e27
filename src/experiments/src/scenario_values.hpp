#pragma once
// Strict parsing of scenario values from text (and formatting back): the whole text must be
// the value, numbers must be finite. Failures throw std::invalid_argument with what was
// expected ("expected a number in [0, 1], got 'abc'").
#include <cstdint>
#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace experiments::detail {

struct NumberRange {
  std::optional<double> lo;
  std::optional<double> hi;
  bool lo_open = false;
  bool hi_open = false;

  static NumberRange any() { return {}; }
  static NumberRange at_least(double lo) { return {lo, std::nullopt, false, false}; }
  static NumberRange above(double lo) { return {lo, std::nullopt, true, false}; }
  static NumberRange closed(double lo, double hi) { return {lo, hi, false, false}; }
  static NumberRange open(double lo, double hi) { return {lo, hi, true, true}; }
  static NumberRange left_open(double lo, double hi) { return {lo, hi, true, false}; }
  bool contains(double v) const;
  std::string describe() const;  // "a number >= 0", "a number in [0, 1]"
};

double parse_number(std::string_view text, const NumberRange& range);
std::int64_t parse_integer(std::string_view text, std::int64_t lo,
                           std::int64_t hi = std::numeric_limits<std::int64_t>::max());
std::uint64_t parse_unsigned(std::string_view text);
bool parse_bool(std::string_view text);
// Indexes in [0, count), separated by spaces (not commas: in a sweep's values a comma separates
// one list from the next); may be empty. No duplicates.
std::vector<int> parse_index_list(std::string_view text, int count, std::string_view what);
// One of `names`; returns its position.
std::size_t parse_choice(std::string_view text, const std::vector<std::string_view>& names);

std::string format_number(double value);  // shortest text that reads back to the same double
// Text as an XML attribute value (&, <, >, " escaped): the scenario and sweep writers.
std::string xml_escaped(std::string_view text);
std::string format_index_list(const std::vector<int>& indexes);

// `path` made canonical, when it names a regular file; else std::invalid_argument: "no such
// file 'PATH'", "'PATH' is a folder, not a file", "'PATH' is not a regular file (...)", or
// "cannot use the path 'PATH': REASON" for a path the system refuses (a name too long, a
// symlink loop). No std::filesystem error escapes: the scenario and sweep readers.
std::filesystem::path existing_file(const std::filesystem::path& path);
inline std::string format_bool(bool b) { return b ? "true" : "false"; }

}  // namespace experiments::detail

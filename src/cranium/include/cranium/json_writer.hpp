#pragma once
// A small streaming JSON writer. Numbers are written in their shortest round-trip form, so
// the same values always give the same bytes (traces are compared byte for byte).
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>

namespace cranium {

class JsonWriter {
 public:
  JsonWriter& begin_object();
  JsonWriter& end_object();
  JsonWriter& begin_array();
  JsonWriter& end_array();
  JsonWriter& key(std::string_view k);

  JsonWriter& value(std::string_view s);
  JsonWriter& value(const char* s) { return value(std::string_view(s)); }
  JsonWriter& value(double d);           // NaN and infinities are written as null
  JsonWriter& value(std::int64_t i);
  JsonWriter& value(std::uint64_t u);
  JsonWriter& value(int i) { return value(static_cast<std::int64_t>(i)); }
  // Any other integer type (unsigned, std::uint32_t, long long, ...), exactly.
  template <class I>
    requires(std::is_integral_v<I> && !std::is_same_v<I, bool>)
  JsonWriter& value(I i) {
    if constexpr (std::is_signed_v<I>) return value(static_cast<std::int64_t>(i));
    else return value(static_cast<std::uint64_t>(i));
  }
  JsonWriter& value(bool b);
  JsonWriter& null();
  JsonWriter& values(std::span<const double> ds);  // an array of numbers
  // d rounded to `places` decimals (0..9), trailing zeros dropped: 0.62915 -> 0.6292 at 4.
  // Cheaper than value(d) where fewer digits are all a reader needs.
  JsonWriter& decimal(double d, int places);

  template <class T>
  JsonWriter& field(std::string_view k, const T& v) { key(k); return value(v); }

  const std::string& str() const { return out_; }
  std::string take() { return std::move(out_); }
  void clear();

 private:
  void comma();
  std::string out_;
  bool need_comma_ = false;
};

}  // namespace cranium

#include <cranium/json_writer.hpp>
#include <cranium/random.hpp>
#include <gtest/gtest.h>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <string>
#include <nlohmann/json.hpp>

namespace cranium {
namespace {

TEST(JsonWriter, SeparatesNestedValuesWithCommas) {
  JsonWriter w;
  w.begin_object();
  w.field("a", 1);
  w.key("b").begin_array().value(1).value(2).begin_object().field("c", true).end_object().end_array();
  w.key("d").null();
  w.key("e").begin_object().end_object();
  w.key("f").begin_array().end_array();
  w.end_object();
  EXPECT_EQ(w.str(), R"({"a":1,"b":[1,2,{"c":true}],"d":null,"e":{},"f":[]})");
}

TEST(JsonWriter, WritesShortestRoundTripNumbers) {
  JsonWriter w;
  w.begin_array().value(0.1).value(1.0).value(-2.5).value(1e21).value(5e-324).value(1.0 / 3.0).end_array();
  EXPECT_EQ(w.str(), "[0.1,1,-2.5,1e+21,5e-324,0.3333333333333333]");
}

TEST(JsonWriter, RandomDoublesRoundTripExactly) {
  Random rng(7);
  JsonWriter w;
  std::vector<double> written;
  w.begin_array();
  for (int i = 0; i < 2000; ++i) {
    const double d = rng.normal(0.0, 1e3) * std::pow(10.0, rng.uniform(-30.0, 30.0));
    written.push_back(d);
    w.value(d);
  }
  w.end_array();
  const nlohmann::json parsed = nlohmann::json::parse(w.str());
  ASSERT_EQ(parsed.size(), written.size());
  for (std::size_t i = 0; i < written.size(); ++i) EXPECT_EQ(parsed[i].get<double>(), written[i]);
}

std::string to_chars_string(double d) {
  char buf[32];
  const auto result = std::to_chars(buf, buf + sizeof buf, d);
  return std::string(buf, result.ptr);
}

// The writer has a fast path for short decimals (at most 3 fraction digits, 5 digits in
// all); every double it can take is the nearest double to some m / 10^k with m < 100000
// and k <= 3, so this covers all of them, both signs, plus their neighbours.
TEST(JsonWriter, ShortDecimalsMatchToCharsExactly) {
  const double scales[] = {1.0, 10.0, 100.0, 1000.0};
  JsonWriter w;
  for (const double scale : scales) {
    for (std::uint32_t m = 0; m < 100000; ++m) {
      const double d = static_cast<double>(m) / scale;
      for (const double x : {d, -d, std::nextafter(d, 1e6), std::nextafter(d, -1e6)}) {
        w.clear();
        w.value(x);
        ASSERT_EQ(w.str(), to_chars_string(x)) << m << " / " << scale;
      }
    }
  }
  for (const double x : {1e5, 99999.5, 100000.25, 0.0001, 0.0005, 123456.0, 1e-300}) {
    w.clear();
    w.value(x);
    EXPECT_EQ(w.str(), to_chars_string(x));
  }
}

TEST(JsonWriter, NaNAndInfinitiesAreNull) {
  JsonWriter w;
  w.begin_array()
      .value(std::numeric_limits<double>::quiet_NaN())
      .value(std::numeric_limits<double>::infinity())
      .value(-std::numeric_limits<double>::infinity())
      .end_array();
  EXPECT_EQ(w.str(), "[null,null,null]");
}

TEST(JsonWriter, EscapesStrings) {
  JsonWriter w;
  w.begin_object().field("k\"ey", std::string_view("a\"b\\c\nd\te\x01\x1f\r\b\f \xc3\xa9/")).end_object();
  EXPECT_EQ(w.str(), "{\"k\\\"ey\":\"a\\\"b\\\\c\\nd\\te\\u0001\\u001f\\r\\b\\f \xc3\xa9/\"}");
  const nlohmann::json parsed = nlohmann::json::parse(w.str());
  EXPECT_EQ(parsed["k\"ey"].get<std::string>(), "a\"b\\c\nd\te\x01\x1f\r\b\f \xc3\xa9/");
}

// Reference escaper, one character at a time, as JSON defines it.
std::string escaped_reference(std::string_view s) {
  std::string out = "\"";
  for (const char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '"') out += "\\\"";
    else if (c == '\\') out += "\\\\";
    else if (c == '\b') out += "\\b";
    else if (c == '\f') out += "\\f";
    else if (c == '\n') out += "\\n";
    else if (c == '\r') out += "\\r";
    else if (c == '\t') out += "\\t";
    else if (u < 0x20) {
      char code[7];
      std::snprintf(code, sizeof code, "\\u%04x", u);
      out += code;
    } else out += c;
  }
  return out + "\"";
}

// Strings are scanned for characters to escape eight bytes at a time: put every byte value
// at every position of strings of lengths 1 to 80 (short and long paths, whole words and tails)
TEST(JsonWriter, EveryByteAtEveryPositionEscapesAsTheReference) {
  JsonWriter w;
  for (std::size_t length = 1; length <= 80; ++length) {
    for (std::size_t at = 0; at < length; ++at) {
      for (int byte = 0; byte < 256; ++byte) {
        std::string s(length, 'a');
        s[at] = static_cast<char>(byte);
        if (length > 2 && at + 1 < length) s[length - 1] = static_cast<char>(0x7f + (byte & 1) * 0x21);  // DEL or 0xa0
        w.clear();
        w.value(std::string_view(s));
        ASSERT_EQ(w.str(), escaped_reference(s)) << "length " << length << " at " << at << " byte " << byte;
      }
    }
  }
}

TEST(JsonWriter, StringsAfterACommaShortLongAndEscapedAlike) {
  // short plain strings are written in one piece with their comma and colon; long or escaped
  // ones in parts: the bytes are the same
  const std::string long_name(100, 'n');
  const std::string exactly_short(64, 's');
  JsonWriter w;
  w.begin_object()
      .field("a", std::string_view("x"))
      .field("b\\", std::string_view("y\n"))
      .field(long_name, std::string_view(exactly_short))
      .field(exactly_short, std::string_view(long_name))
      .key("")
      .begin_array()
      .value(std::string_view(""))
      .value(std::string_view("\\"))
      .value(std::string_view(long_name + "\""))
      .end_array()
      .end_object();
  EXPECT_EQ(w.str(), "{\"a\":\"x\",\"b\\\\\":\"y\\n\",\"" + long_name + "\":\"" + exactly_short + "\",\"" +
                         exactly_short + "\":\"" + long_name + "\",\"\":[\"\",\"\\\\\",\"" + long_name +
                         "\\\"\"]}");
  const nlohmann::json parsed = nlohmann::json::parse(w.str());
  EXPECT_EQ(parsed["b\\"].get<std::string>(), "y\n");
  EXPECT_EQ(parsed[long_name].get<std::string>(), exactly_short);
  EXPECT_EQ(parsed[""][2].get<std::string>(), long_name + "\"");
}

TEST(JsonWriter, WritesIntegersExactly) {
  JsonWriter w;
  w.begin_array()
      .value(std::numeric_limits<std::int64_t>::min())
      .value(std::numeric_limits<std::uint64_t>::max())
      .value(-7)
      .value(false)
      .end_array();
  EXPECT_EQ(w.str(), "[-9223372036854775808,18446744073709551615,-7,false]");
}

TEST(JsonWriter, FieldsTakeAnyIntegerOrFloatingType) {
  JsonWriter w;
  w.begin_object()
      .field("u", 7u)
      .field("u32", std::uint32_t{4000000000u})
      .field("ll", -5LL)
      .field("u16", std::uint16_t{65535})
      .field("f", 0.5f)
      .field("b", true)
      .field("s", std::string("text"))
      .end_object();
  EXPECT_EQ(w.str(), R"({"u":7,"u32":4000000000,"ll":-5,"u16":65535,"f":0.5,"b":true,"s":"text"})");
}

TEST(JsonWriter, ValuesWritesAnArrayOfNumbers) {
  JsonWriter w;
  const double xyz[] = {1.5, -0.0, 2.0};
  w.values(xyz);
  EXPECT_EQ(w.str(), "[1.5,-0,2]");
}

TEST(JsonWriter, DecimalRoundsToItsPlacesAndDropsTrailingZeros) {
  JsonWriter w;
  w.begin_array().decimal(0.62915, 4).decimal(0.5, 4).decimal(1.0, 4).decimal(-0.00004, 4).decimal(-2.34567, 2)
      .decimal(0.0001, 4).decimal(12.3456789, 0).decimal(std::nan(""), 4).end_array();
  EXPECT_EQ(w.str(), "[0.6292,0.5,1,0,-2.35,0.0001,12,null]");
  EXPECT_THROW(w.decimal(1.0, 10), std::invalid_argument);
}

TEST(JsonWriter, DecimalParsesToTheValueRoundedToItsPlaces) {
  for (const double d : {0.123456, 0.99995, 0.73351, 0.05}) {
    JsonWriter w;
    w.decimal(d, 4);
    EXPECT_EQ(std::stod(w.str()), std::round(d * 1e4) / 1e4) << w.str();
  }
}

TEST(JsonWriter, ClearAndTakeStartAfresh) {
  JsonWriter w;
  w.begin_object().field("a", 1).end_object();
  EXPECT_EQ(w.take(), R"({"a":1})");
  w.clear();
  w.begin_object().field("b", 2).end_object();
  EXPECT_EQ(w.str(), R"({"b":2})");  // no stray comma from the earlier object
}

}  // namespace
}  // namespace cranium

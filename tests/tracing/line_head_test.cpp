#include "tracing/line_head.hpp"

#include <gtest/gtest.h>

#include <charconv>
#include <random>
#include <string>

namespace tracing {
namespace {

TEST(LineHead, ReadsTimeWorkspaceEventAndAPostsId) {
  const auto h = read_head(R"({"t":1500,"ws":"physical","ev":"post","id":281474976710657,"type":"ping"})");
  ASSERT_TRUE(h);
  EXPECT_EQ(h->t, 1500);
  EXPECT_EQ(h->ws, "physical");
  EXPECT_EQ(h->ev, "post");
  EXPECT_EQ(h->id, 281474976710657u);
}

TEST(LineHead, OnlyPostsHaveAnId) {
  const auto h = read_head(R"({"t":0,"ws":"physical","ev":"expire","id":7,"type":"ping"})");
  ASSERT_TRUE(h);
  EXPECT_FALSE(h->id);
}

TEST(LineHead, RefusesWhatIsNotATraceLine) {
  EXPECT_FALSE(read_head(""));
  EXPECT_FALSE(read_head(R"({"ws":"physical","t":1,"ev":"post"})"));
  EXPECT_FALSE(read_head(R"({"t":x,"ws":"physical","ev":"post"})"));
  EXPECT_FALSE(read_head(R"({"t":1,"ws":"physical)"));
}

// read_head as it was written first, on std::from_chars: the fast one must read every line as
// this one does.
template <class Number>
bool reference_number(std::string_view line, std::size_t& at, std::string_view prefix, Number& out) {
  if (line.substr(at, prefix.size()) != prefix) return false;
  const char* begin = line.data() + at + prefix.size();
  const auto [end, ec] = std::from_chars(begin, line.data() + line.size(), out);
  if (ec != std::errc()) return false;
  at = static_cast<std::size_t>(end - line.data());
  return true;
}
bool reference_string(std::string_view line, std::size_t& at, std::string_view prefix, std::string_view& out) {
  if (line.substr(at, prefix.size()) != prefix) return false;
  const std::size_t begin = at + prefix.size();
  const std::size_t end = line.find('"', begin);
  if (end == std::string_view::npos) return false;
  out = line.substr(begin, end - begin);
  at = end + 1;
  return true;
}
std::optional<LineHead> reference_head(std::string_view line) {
  LineHead h;
  std::size_t at = 0;
  if (!reference_number(line, at, "{\"t\":", h.t)) return std::nullopt;
  if (!reference_string(line, at, ",\"ws\":\"", h.ws)) return std::nullopt;
  if (!reference_string(line, at, ",\"ev\":\"", h.ev)) return std::nullopt;
  std::uint64_t id = 0;
  if (h.ev == "post" && reference_number(line, at, ",\"id\":", id)) h.id = id;
  return h;
}

TEST(LineHead, ReadsEveryLineAsFromCharsDoes) {
  std::mt19937_64 random(16);
  const auto pick = [&](std::initializer_list<std::string> options) {
    return *(options.begin() + static_cast<std::ptrdiff_t>(random() % options.size()));
  };
  const auto number = [&](bool sign) {
    std::string n = sign && random() % 4 == 0 ? "-" : "";
    const std::size_t digits = random() % 22;  // none, and past what 64 bits hold
    for (std::size_t i = 0; i < digits; ++i) n += static_cast<char>('0' + random() % 10);
    return pick({n, n, n, "9223372036854775807", "-9223372036854775808", "9223372036854775808",
                 "-9223372036854775809", "18446744073709551615", "18446744073709551616", "+1", "x"});
  };
  int compared = 0;
  for (int i = 0; i < 20000; ++i) {
    std::string line = "{\"t\":" + number(true) + ",\"ws\":\"" + pick({"physical", "mission", "", "a\\"}) +
                       "\",\"ev\":\"" + pick({"post", "post", "win", "pos"}) + "\"" +
                       pick({",\"id\":", ",\"id\":", ",\"i\":", ""}) + number(false) + pick({",\"type\":\"ping\"}", "}", ""});
    if (random() % 3 == 0) line.resize(random() % (line.size() + 1));  // cut anywhere
    if (!line.empty() && random() % 5 == 0) line[random() % line.size()] = pick({"\"", "-", "0", ","})[0];
    const std::optional<LineHead> fast = read_head(line), slow = reference_head(line);
    ASSERT_EQ(fast.has_value(), slow.has_value()) << line;
    if (!fast) continue;
    ++compared;
    ASSERT_EQ(fast->t, slow->t) << line;
    ASSERT_EQ(fast->ws, slow->ws) << line;
    ASSERT_EQ(fast->ev, slow->ev) << line;
    ASSERT_EQ(fast->id, slow->id) << line;
  }
  EXPECT_GT(compared, 5000);
}

}  // namespace
}  // namespace tracing

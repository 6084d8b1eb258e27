#include "tracing/line_head.hpp"

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace tracing

#include "tracing/provenance.hpp"

#include <gtest/gtest.h>

#include "tracing_test_support.hpp"

namespace tracing {
namespace {

using namespace tracing::testing;

// raw 1, 2 -> single 3 (from 1), single 4 (from 2) -> complex 5 (from 3, 4) -> copy 9 in mission
// -> behavior 10 (from 9, and 3 again)
std::vector<std::string> chain() {
  return {post(0, "physical", 1, "raw_bumper_contact", "sensory_motor_services", ""),
          post(0, "physical", 2, "raw_bumper_contact", "sensory_motor_services", ""),
          post(10, "physical", 3, "bumper_single_percept", "bumper_preprocessor", "1", 0.6),
          post(10, "physical", 4, "bumper_single_percept", "bumper_preprocessor", "2", 0.6),
          post(2500, "physical", 5, "bumper_complex_percept", "bumper_aggregator", "3,4", 0.8),
          post(2500, "mission", 9, "bumper_complex_percept", "link:physical", "5", 0.8),
          post(4100, "mission", 10, "simple_behavior", "bump_reflex", "9,3", 0.9)};
}

TEST(Provenance, ReachesTheRawItemsThroughEveryProcessor) {
  TempDir dir;
  write_trace(dir.path(), chain());
  const TraceReader trace(dir.path());
  const ProvenanceNode root = provenance(trace, 10);
  EXPECT_EQ(root.type, "simple_behavior");
  EXPECT_EQ(root.by, "bump_reflex");
  EXPECT_EQ(root.t, 4100);
  ASSERT_EQ(root.sources.size(), 2u);
  const ProvenanceNode& copy = root.sources[0];
  EXPECT_EQ(copy.by, "link:physical");
  ASSERT_EQ(copy.sources.size(), 1u);
  const ProvenanceNode& complex = copy.sources[0];
  EXPECT_EQ(complex.workspace, "physical");
  ASSERT_EQ(complex.sources.size(), 2u);
  ASSERT_EQ(complex.sources[0].sources.size(), 1u);
  EXPECT_TRUE(complex.sources[0].sources[0].raw());
  EXPECT_EQ(complex.sources[0].sources[0].type, "raw_bumper_contact");
  EXPECT_TRUE(root.sources[1].repeated);  // item 3 again: its sources are not repeated
  EXPECT_TRUE(root.sources[1].sources.empty());
}

TEST(Provenance, PrintsAnIndentedTree) {
  TempDir dir;
  write_trace(dir.path(), chain());
  const TraceReader trace(dir.path());
  EXPECT_EQ(format_provenance(provenance(trace, 10)),
            "10 simple_behavior in mission by bump_reflex, t = 4.100 s, activation 0.9\n"
            "  9 bumper_complex_percept in mission by link:physical, t = 2.500 s, activation 0.8\n"
            "    5 bumper_complex_percept in physical by bumper_aggregator, t = 2.500 s, activation 0.8\n"
            "      3 bumper_single_percept in physical by bumper_preprocessor, t = 0.010 s, activation 0.6\n"
            "        1 raw_bumper_contact in physical by sensory_motor_services, t = 0.000 s, activation 0.5 (raw)\n"
            "      4 bumper_single_percept in physical by bumper_preprocessor, t = 0.010 s, activation 0.6\n"
            "        2 raw_bumper_contact in physical by sensory_motor_services, t = 0.000 s, activation 0.5 (raw)\n"
            "  3 bumper_single_percept in physical by bumper_preprocessor, t = 0.010 s, activation 0.6 (its sources are shown above)\n");
}

TEST(Provenance, SaysWhatTheTraceDoesNotHave) {
  TempDir dir;
  write_trace(dir.path(), {post(0, "physical", 3, "bumper_single_percept", "p", "77")});
  const TraceReader trace(dir.path());
  const ProvenanceNode root = provenance(trace, 3);
  ASSERT_EQ(root.sources.size(), 1u);
  EXPECT_FALSE(root.sources[0].found);
  EXPECT_NE(format_provenance(root).find("77 (not in the trace"), std::string::npos);
}

TEST(Provenance, StopsAtItsNodeLimit) {
  TempDir dir;
  std::vector<std::string> lines;
  std::string from;
  for (int i = 1; i <= 50; ++i) {
    lines.push_back(post(0, "physical", static_cast<unsigned>(i), "raw", "s", ""));
    from += (i > 1 ? "," : "") + std::to_string(i);
  }
  lines.push_back(post(10, "physical", 100, "big", "p", from));
  write_trace(dir.path(), lines);
  const TraceReader trace(dir.path());
  const ProvenanceNode root = provenance(trace, 100, 11);
  EXPECT_EQ(root.sources.size(), 10u);
  EXPECT_EQ(root.sources_left_out, 40u);
  EXPECT_NE(format_provenance(root).find("... 40 more sources left out"), std::string::npos);
}

// read_sources: the same posts as read_post gives, found by walking "from" by hand.
void expect_same_posts(const TraceReader& trace, const std::unordered_map<std::uint64_t, ItemPost>& posts,
                       const std::vector<std::uint64_t>& expected) {
  EXPECT_EQ(posts.size(), expected.size());
  for (const std::uint64_t id : expected) {
    SCOPED_TRACE(id);
    const auto it = posts.find(id);
    ASSERT_NE(it, posts.end());
    const std::optional<ItemPost> one = read_post(trace, id);
    ASSERT_TRUE(one);
    EXPECT_EQ(it->second.id, one->id);
    EXPECT_EQ(it->second.t, one->t);
    EXPECT_EQ(it->second.workspace, one->workspace);
    EXPECT_EQ(it->second.type, one->type);
    EXPECT_EQ(it->second.by, one->by);
    EXPECT_EQ(it->second.activation, one->activation);
    EXPECT_EQ(it->second.from, one->from);
  }
}

TEST(Provenance, ReadsEverySourceOfItsRootsInOnePass) {
  TempDir dir;
  std::vector<std::string> lines = chain();
  lines.push_back(post(4200, "mission", 11, "simple_behavior", "p", "77,10"));  // 77: not in the trace
  const TraceIndex index = write_trace(dir.path(), lines);
  ASSERT_GE(index.frames.size(), 3u);  // posts in three frames (2 s each)
  const TraceReader trace(dir.path());
  const std::vector<std::uint64_t> roots = {11, 4};
  const auto posts = read_sources(trace, roots, 100);
  ASSERT_TRUE(posts);
  expect_same_posts(trace, *posts, {11, 10, 9, 5, 4, 3, 2, 1});
  // no more than the limit: the eight found are too many for seven
  EXPECT_TRUE(read_sources(trace, roots, 8));
  EXPECT_FALSE(read_sources(trace, roots, 7));
}

TEST(Provenance, ReadsSourcesPostedAfterWhatTheyMade) {
  // a trace out of causal order (hand-made): 20, early, names 21 and 22, posted later
  TempDir dir;
  write_trace(dir.path(), {post(0, "physical", 20, "complex", "p", "21,22"),
                           post(4000, "physical", 21, "single", "q", "23"),
                           post(4100, "physical", 22, "single", "q", ""),
                           post(4200, "physical", 23, "raw", "s", "")});
  const TraceReader trace(dir.path());
  const std::vector<std::uint64_t> roots = {20};
  const auto posts = read_sources(trace, roots, 100);
  ASSERT_TRUE(posts);
  expect_same_posts(trace, *posts, {20, 21, 22, 23});
}

TEST(Provenance, FindsManyPostsAsItFindsEach) {
  TempDir dir;
  write_trace(dir.path(), chain());
  const TraceReader trace(dir.path());
  const std::vector<std::uint64_t> ids = {10, 1, 77, 5, 1, 9};
  const auto lines = trace.find_posts(ids);
  EXPECT_EQ(lines.size(), 4u);  // 77 is not there; 1 asked twice
  for (const std::uint64_t id : ids) {
    const std::optional<std::string> one = trace.find_post(id);
    ASSERT_EQ(lines.contains(id), one.has_value()) << id;
    if (one) {
      EXPECT_EQ(lines.at(id), *one) << id;
    }
  }
}

}  // namespace
}  // namespace tracing

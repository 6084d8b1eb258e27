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

}  // namespace
}  // namespace tracing

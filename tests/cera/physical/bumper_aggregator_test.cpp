#include "physical_fixture.hpp"

namespace cera::test {
namespace {

struct BumperAggregatorTest : ::testing::Test {
  Bench bench;
  void SetUp() override {
    bench.accept<RawBumperContact>("bumper_service")
        .accept<BodyState>("proprioception")
        .add(std::make_unique<BumperPreprocessor>(pioneer_panels()))
        .add(std::make_unique<BumperAggregator>(pioneer_panels(), BumperAggregatorConfig{60}))
        .build();
  }
  std::vector<BumperComplexPercept> complexes() { return bench.payloads<BumperComplexPercept>(); }
};

TEST_F(BumperAggregatorTest, Figure13PressingB2B3B4GivesB2LeftAndB4RightReferents) {
  // paper b2, b3, b4 (left to right) are our panels 3 (+19), 2 (0) and 1 (-19)
  bench.post(contact(3, true, 1000));
  bench.post(contact(2, true, 1003));
  bench.post(contact(1, true, 1005));
  bench.cycle_at(1010);

  const auto items = bench.items<BumperComplexPercept>();
  ASSERT_EQ(items.size(), 1u);
  const BumperComplexPercept& c = items[0]->as<BumperComplexPercept>();
  EXPECT_EQ(c.panels, (std::vector<int>{1, 2, 3}));  // right to left
  EXPECT_TRUE(c.front);
  EXPECT_DOUBLE_EQ(c.left_angle, deg_to_rad(19 + 12));
  EXPECT_DOUBLE_EQ(c.right_angle, deg_to_rad(-19 - 12));

  // CJ: left j-referent = b2's left (BR at 19 + 12 deg), right = b4's right (BR at -19 - 12),
  // j = BR at the middle angle, time = the earliest contact
  const auto singles = bench.items<BumperSinglePercept>();
  ASSERT_EQ(singles.size(), 3u);
  const cranium::ContentItem& b2 = *singles[0];
  const cranium::ContentItem& b4 = *singles[2];
  ASSERT_EQ(b2.as<BumperSinglePercept>().panel, 3);
  ASSERT_EQ(b4.as<BumperSinglePercept>().panel, 1);
  EXPECT_TRUE(near(referent(*items[0], 1), referent(b2, 1)));
  EXPECT_TRUE(near(referent(*items[0], 2), referent(b4, 2)));
  EXPECT_TRUE(near(referent(*items[0], 1), {kBumperRadius * std::cos(deg_to_rad(31)),
                                            kBumperRadius * std::sin(deg_to_rad(31))}));
  EXPECT_TRUE(near(referent(*items[0], 2), {kBumperRadius * std::cos(deg_to_rad(31)),
                                            -kBumperRadius * std::sin(deg_to_rad(31))}));
  EXPECT_TRUE(near(referent(*items[0], 0), {kBumperRadius, 0.0}));
  EXPECT_EQ(items[0]->index.time(), 1000);
  // provenance: the run's single percepts, right to left
  EXPECT_EQ(items[0]->provenance,
            (std::vector<cranium::ItemId>{singles[2]->id, singles[1]->id, singles[0]->id}));
}

TEST_F(BumperAggregatorTest, PanelsNotSideBySideMakeSeparateComplexPercepts) {
  bench.post(contact(0, true, 100));
  bench.post(contact(2, true, 100));
  bench.cycle_at(100);
  const auto c = complexes();
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c[0].panels, std::vector<int>{0});
  EXPECT_EQ(c[1].panels, std::vector<int>{2});
}

TEST_F(BumperAggregatorTest, PressWithinTheWindowJoinsAHeldNeighbour) {
  bench.post(contact(2, true, 100));
  bench.cycle_at(100);
  bench.post(contact(3, true, 140));
  bench.cycle_at(150);
  const auto c = complexes();
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c[0].panels, std::vector<int>{2});
  EXPECT_EQ(c[1].panels, (std::vector<int>{2, 3}));
}

TEST_F(BumperAggregatorTest, PressLaterThanTheWindowStandsAlone) {
  bench.post(contact(2, true, 100));
  bench.cycle_at(100);
  bench.post(contact(3, true, 200));  // 100 ms later: a new contact, not the same one
  bench.cycle_at(200);
  const auto c = complexes();
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c[1].panels, std::vector<int>{3});
}

TEST_F(BumperAggregatorTest, EveryPanelOfARunIsWithinTheWindowOfEveryOther) {
  // 1 at 0, 2 at 50, 3 at 100: 1 and 3 are 100 ms apart, so they are not one contact
  bench.post(contact(1, true, 0));
  bench.post(contact(2, true, 50));
  bench.post(contact(3, true, 100));
  bench.cycle_at(100);
  const auto c = complexes();
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c[0].panels, (std::vector<int>{1, 2}));
  EXPECT_EQ(c[1].panels, (std::vector<int>{2, 3}));
}

TEST_F(BumperAggregatorTest, ReleasedPanelDoesNotJoin) {
  bench.post(contact(2, true, 100));
  bench.cycle_at(100);
  bench.post(contact(2, false, 110));
  bench.post(contact(3, true, 120));
  bench.cycle_at(120);
  const auto c = complexes();
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c[1].panels, std::vector<int>{3});
}

TEST_F(BumperAggregatorTest, ReleaseMakesNoComplexPercept) {
  bench.post(contact(2, false, 100));
  bench.cycle_at(100);
  EXPECT_TRUE(complexes().empty());
}

TEST_F(BumperAggregatorTest, RearRunIsListedRightToLeftAsSeenFromTheRobotCentre) {
  // rear panels 9 (128 deg, the robot's left) and 8 (161 deg): counter-clockwise is 9 -> 8
  bench.post(contact(8, true, 100));
  bench.post(contact(9, true, 101));
  bench.cycle_at(110);
  const auto items = bench.items<BumperComplexPercept>();
  ASSERT_EQ(items.size(), 1u);
  const BumperComplexPercept& c = items[0]->as<BumperComplexPercept>();
  EXPECT_FALSE(c.front);
  EXPECT_EQ(c.panels, (std::vector<int>{9, 8}));
  EXPECT_NEAR(c.left_angle, deg_to_rad(161 + 12), 1e-12);
  EXPECT_NEAR(c.right_angle, deg_to_rad(128 - 12), 1e-12);
  EXPECT_TRUE(near(referent(*items[0], 0), at_angle_deg((173 + 116) / 2.0)));
  EXPECT_TRUE(near(referent(*items[0], 1), at_angle_deg(173)));
  EXPECT_TRUE(near(referent(*items[0], 2), at_angle_deg(116)));
}

TEST_F(BumperAggregatorTest, RearCentreRunSpansTheBackwardDirection) {
  bench.post(contact(6, true, 100));  // 199 deg
  bench.post(contact(7, true, 100));  // 180
  bench.post(contact(8, true, 100));  // 161
  bench.cycle_at(100);
  const auto items = bench.items<BumperComplexPercept>();
  ASSERT_EQ(items.size(), 1u);
  EXPECT_EQ(items[0]->as<BumperComplexPercept>().panels, (std::vector<int>{8, 7, 6}));
  EXPECT_TRUE(near(referent(*items[0], 0), {-kBumperRadius, 0.0}));
  EXPECT_TRUE(near(referent(*items[0], 1), at_angle_deg(211)));
  EXPECT_TRUE(near(referent(*items[0], 2), at_angle_deg(149)));
}

TEST_F(BumperAggregatorTest, FrontAndRearArraysNeverJoin) {
  bench.post(contact(4, true, 100));  // front +52
  bench.post(contact(9, true, 100));  // rear +128
  bench.cycle_at(100);
  const auto c = complexes();
  ASSERT_EQ(c.size(), 2u);
  EXPECT_TRUE(c[0].front);
  EXPECT_FALSE(c[1].front);
}

TEST(BumperAggregatorConfig, RejectsANegativeWindow) {
  EXPECT_TRUE(contains(error_of([] { BumperAggregator a(pioneer_panels(), {-1}); }), "window_ms"));
}

}  // namespace
}  // namespace cera::test

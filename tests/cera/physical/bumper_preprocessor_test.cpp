#include "physical_fixture.hpp"

namespace cera::test {
namespace {

struct BumperPreprocessorTest : ::testing::Test {
  Bench bench;
  void SetUp() override {
    bench.accept<RawBumperContact>("bumper_service")
        .accept<BodyState>("proprioception")
        .add(std::make_unique<BumperPreprocessor>(pioneer_panels()))
        .build();
  }
};

TEST_F(BumperPreprocessorTest, PressIsJIndexedByEquation3) {
  bench.post(body_at({2.0, 1.0, 0.25}, 990));
  bench.cycle_at(990);
  bench.post(contact(3, true, 1234));  // the +19 degree panel (paper b2)
  bench.cycle_at(1240);
  const auto items = bench.items<BumperSinglePercept>();
  ASSERT_EQ(items.size(), 1u);
  const BumperSinglePercept& p = items[0]->as<BumperSinglePercept>();
  EXPECT_EQ(p.panel, 3);
  EXPECT_TRUE(p.front);
  EXPECT_TRUE(p.pressed);
  EXPECT_DOUBLE_EQ(p.angle, deg_to_rad(19));
  EXPECT_DOUBLE_EQ(p.radius, kBumperRadius);
  EXPECT_DOUBLE_EQ(p.sensed_from.x, 2.0);
  // j = (BR cos BA, BR sin BA); left at BA + half width, right at BA - half width
  EXPECT_TRUE(near(referent(*items[0], 0), at_angle_deg(19)));
  EXPECT_TRUE(near(referent(*items[0], 1), at_angle_deg(19 + 12)));
  EXPECT_TRUE(near(referent(*items[0], 2), at_angle_deg(19 - 12)));
  EXPECT_EQ(items[0]->index.time(), 1234);
}

TEST_F(BumperPreprocessorTest, ReleaseIsAPerceptToo) {
  bench.post(contact(0, false, 50));
  bench.cycle_at(50);
  const BumperSinglePercept p = bench.payloads<BumperSinglePercept>().at(0);
  EXPECT_FALSE(p.pressed);
  EXPECT_DOUBLE_EQ(p.angle, deg_to_rad(-52));
}

TEST_F(BumperPreprocessorTest, RearPanelIsJIndexedAtItsOwnAngle) {
  bench.post(contact(7, true, 50));  // rear centre, 180 degrees
  bench.cycle_at(50);
  const auto items = bench.items<BumperSinglePercept>();
  ASSERT_EQ(items.size(), 1u);
  EXPECT_FALSE(items[0]->as<BumperSinglePercept>().front);
  EXPECT_TRUE(near(referent(*items[0], 0), {-kBumperRadius, 0.0}));
  EXPECT_TRUE(near(referent(*items[0], 1), at_angle_deg(192)));  // counter-clockwise edge
  EXPECT_TRUE(near(referent(*items[0], 2), at_angle_deg(168)));
}

TEST_F(BumperPreprocessorTest, UnknownPanelIsAClearError) {
  bench.post(contact(10, true, 50));
  const std::string error = error_of([&] { bench.cycle_at(50); });
  EXPECT_TRUE(contains(error, "bumper_preprocessor")) << error;
  EXPECT_TRUE(contains(error, "panel 10")) << error;
  EXPECT_TRUE(contains(error, "0, 1, 2, 3, 4, 5, 6, 7, 8, 9")) << error;
}

TEST(BumperPreprocessorConfig, RejectsDuplicateAndMalformedPanels) {
  std::vector<BumperPanel> panels = pioneer_panels();
  panels[4].index = 3;
  EXPECT_TRUE(contains(error_of([&] { BumperPreprocessor p(panels); }), "listed twice"));
  panels = pioneer_panels();
  panels[1].radius = 0.0;
  EXPECT_TRUE(contains(error_of([&] { BumperPreprocessor p(panels); }), "expected > 0"));
}

}  // namespace
}  // namespace cera::test

#include <cranium/context_index.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace cranium {
namespace {

constexpr Dimension kRange("range");
constexpr Dimension kHue("hue");

ContextIndex at(double x, double y) {
  ContextIndex index;
  index.add_referent({x, y, 0.0});
  return index;
}

ContextCommand location_command(double x, double y, LocationMetric metric = LocationMetric::euclidean) {
  ContextCommand c;
  c.target = at(x, y);
  c.metric = metric;
  return c;
}

TEST(ContextIndex, FirstReferentIsPrimary) {
  ContextIndex index;
  EXPECT_EQ(index.primary(), nullptr);
  index.add_referent({1, 2, 3}).add_referent({4, 5, 6});
  ASSERT_NE(index.primary(), nullptr);
  EXPECT_EQ(*index.primary(), (Referent{1, 2, 3}));
  ASSERT_EQ(index.referents().size(), 2u);
  EXPECT_EQ(index.referents()[1], (Referent{4, 5, 6}));
}

TEST(ContextIndex, RejectsReferentsPastTheMaximum) {
  ContextIndex index;
  for (std::size_t i = 0; i < ContextIndex::kMaxReferents; ++i) index.add_referent({1, 0, 0});
  EXPECT_THROW(index.add_referent({1, 0, 0}), std::length_error);
  EXPECT_EQ(index.referents().size(), ContextIndex::kMaxReferents);
}

TEST(ContextIndex, NamedDimensionsAreSetReplacedAndKeptInOrder) {
  ContextIndex index;
  index.set(kRange, 2.0).set(kHue, 0.3).set(kRange, 5.0);
  EXPECT_EQ(index.dimension_count(), 2u);
  EXPECT_EQ(index.get(kRange), 5.0);
  EXPECT_EQ(index.get(Dimension("range")), 5.0);  // identity is the name
  EXPECT_EQ(index.get(Dimension("other")), std::nullopt);
  EXPECT_EQ(index.dimension(0).first, kRange);
  EXPECT_EQ(index.dimension(1).first.name(), "hue");
  EXPECT_THROW((void)index.dimension(2), std::out_of_range);
}

TEST(ContextIndex, RejectsDimensionsPastTheMaximum) {
  ContextIndex index;
  const char* names[] = {"a", "b", "c", "d", "e", "f"};
  for (const char* n : names) index.set(Dimension(n), 1.0);
  EXPECT_THROW(index.set(Dimension("g"), 1.0), std::length_error);
  EXPECT_NO_THROW(index.set(Dimension("a"), 2.0));  // replacing still works when full
}

// A copy writes only the entries in use: it must still give every one of them, with the
// time, and copying a smaller index over a fuller one must leave only the smaller one's.
TEST(ContextIndex, CopiesKeepEveryEntryAndAssignmentReplacesAFullerIndex) {
  ContextIndex full;
  for (std::size_t i = 0; i < ContextIndex::kMaxReferents; ++i) {
    full.add_referent({static_cast<double>(i), -1.0 * static_cast<double>(i), 0.5});
  }
  const char* names[] = {"a", "b", "c", "d", "e", "f"};
  for (std::size_t i = 0; i < ContextIndex::kMaxDimensions; ++i) {
    full.set(Dimension(names[i]), 10.0 + static_cast<double>(i));
  }
  full.set_time(1234);

  const ContextIndex copy(full);
  ASSERT_EQ(copy.referents().size(), ContextIndex::kMaxReferents);
  for (std::size_t i = 0; i < ContextIndex::kMaxReferents; ++i) {
    EXPECT_EQ(copy.referents()[i], full.referents()[i]) << "referent " << i;
  }
  ASSERT_EQ(copy.dimension_count(), ContextIndex::kMaxDimensions);
  for (std::size_t i = 0; i < ContextIndex::kMaxDimensions; ++i) {
    EXPECT_EQ(copy.dimension(i).first.name(), names[i]);
    EXPECT_EQ(copy.get(Dimension(names[i])), 10.0 + static_cast<double>(i));
  }
  EXPECT_EQ(copy.time(), 1234);

  ContextIndex target = full;
  ContextIndex small;
  small.add_referent({7, 8, 9}).set(kHue, 0.25);
  target = small;
  ASSERT_EQ(target.referents().size(), 1u);
  EXPECT_EQ(target.referents()[0], (Referent{7, 8, 9}));
  EXPECT_EQ(target.dimension_count(), 1u);
  EXPECT_EQ(target.get(kHue), 0.25);
  EXPECT_EQ(target.get(Dimension("a")), std::nullopt);
  EXPECT_EQ(target.time(), std::nullopt);
  EXPECT_THROW((void)target.dimension(1), std::out_of_range);

  target = full;  // and back: the fuller one's entries all return
  EXPECT_EQ(target.referents().size(), ContextIndex::kMaxReferents);
  EXPECT_EQ(target.referents()[3], full.referents()[3]);
  EXPECT_EQ(target.get(Dimension("f")), 15.0);
  EXPECT_EQ(target.time(), 1234);
}

TEST(ContextIndex, TimeIsOptional) {
  ContextIndex index;
  EXPECT_EQ(index.time(), std::nullopt);
  index.set_time(1234);
  EXPECT_EQ(index.time(), 1234);
}

TEST(Kernel, ShapesFollowTheirFormulas) {
  const Kernel inverse{Kernel::Shape::inverse, 2.0};
  const Kernel gaussian{Kernel::Shape::gaussian, 2.0};
  const Kernel linear{Kernel::Shape::linear, 2.0};
  for (const double d : {0.0, 0.5, 1.0, 2.0, 3.0, 10.0}) {
    EXPECT_DOUBLE_EQ(inverse(d), 1.0 / (1.0 + d / 2.0)) << d;
    EXPECT_DOUBLE_EQ(gaussian(d), std::exp(-(d / 2.0) * (d / 2.0) / 2.0)) << d;
    EXPECT_DOUBLE_EQ(linear(d), std::max(0.0, 1.0 - d / 2.0)) << d;
  }
  EXPECT_EQ(inverse(0.0), 1.0);
  EXPECT_EQ(linear(2.5), 0.0);
  EXPECT_EQ(inverse(INFINITY), 0.0);
}

TEST(Kernel, RejectsBadScaleAndNegativeDistance) {
  EXPECT_THROW((Kernel{Kernel::Shape::inverse, 0.0})(1.0), std::invalid_argument);
  EXPECT_THROW((Kernel{Kernel::Shape::gaussian, -1.0})(1.0), std::invalid_argument);
  EXPECT_THROW((Kernel{Kernel::Shape::linear, NAN})(1.0), std::invalid_argument);
  EXPECT_THROW((Kernel{})(-0.5), std::invalid_argument);
  EXPECT_THROW((Kernel{})(NAN), std::invalid_argument);
}

TEST(ContextDistance, EuclideanUsesNearestReferentOfTheItem) {
  ContextIndex item = at(10, 0);
  item.add_referent({3, 4, 0}).add_referent({0, 0, 12});
  const auto d = context_distance(item, location_command(0, 0));
  ASSERT_TRUE(d);
  EXPECT_DOUBLE_EQ(*d, 5.0);
}

TEST(ContextDistance, OnlyTheTargetsPrimaryReferentCounts) {
  ContextCommand c = location_command(0, 0);
  c.target.add_referent({10, 0, 0});  // extent of the target; not used
  EXPECT_DOUBLE_EQ(*context_distance(at(10, 0), c), 10.0);
}

TEST(ContextDistance, BearingMeasuresAnglesBetweenDirections) {
  const ContextCommand c = location_command(2, 0, LocationMetric::bearing);
  EXPECT_NEAR(*context_distance(at(10, 0), c), 0.0, 1e-15);  // same direction, farther away
  EXPECT_NEAR(*context_distance(at(0, 0.5), c), std::numbers::pi / 2, 1e-15);
  EXPECT_NEAR(*context_distance(at(-3, 0), c), std::numbers::pi, 1e-15);
  const double a = 30.0 * std::numbers::pi / 180.0;
  EXPECT_NEAR(*context_distance(at(3 * std::cos(a), -3 * std::sin(a)), c), a, 1e-12);
  // a field-of-view segment between 8 and 14 degrees: the nearest edge decides
  ContextIndex segment = at(std::cos(8 * std::numbers::pi / 180), std::sin(8 * std::numbers::pi / 180));
  segment.add_referent({std::cos(14 * std::numbers::pi / 180), std::sin(14 * std::numbers::pi / 180), 0});
  const ContextCommand toward_12 = location_command(std::cos(12 * std::numbers::pi / 180),
                                                   std::sin(12 * std::numbers::pi / 180),
                                                   LocationMetric::bearing);
  EXPECT_NEAR(*context_distance(segment, toward_12), 2 * std::numbers::pi / 180, 1e-12);
}

TEST(ContextDistance, BearingSkipsReferentsAtTheOrigin) {
  const ContextCommand c = location_command(1, 0, LocationMetric::bearing);
  EXPECT_EQ(context_distance(at(0, 0), c), std::nullopt);  // no direction, no term
  ContextIndex item = at(0, 0);
  item.add_referent({0, 1, 0});
  EXPECT_NEAR(*context_distance(item, c), std::numbers::pi / 2, 1e-15);
}

TEST(ContextDistance, WeightsCombineLocationTimeAndDimensions) {
  ContextIndex item = at(3, 4);
  item.set_time(5000).set(kRange, 1.5);
  ContextCommand c = location_command(0, 0);
  c.target.set_time(2000).set(kRange, 0.5);
  c.weights.location = 4.0;
  c.weights.time = 0.5;
  c.weights.dimensions = {{kRange, 2.0}};
  // sqrt(4 * 5^2 + 0.5 * 3^2 + 2 * 1^2): time in seconds
  EXPECT_DOUBLE_EQ(*context_distance(item, c), std::sqrt(4 * 25.0 + 0.5 * 9.0 + 2 * 1.0));
}

TEST(ContextDistance, TermsEitherSideLacksOrWithoutWeightAreLeftOut) {
  ContextIndex item;  // no referents
  item.set_time(3000);
  ContextCommand c = location_command(0, 0);
  c.weights.time = 1.0;
  EXPECT_EQ(context_distance(item, c), std::nullopt);  // the target has no time
  c.target.set_time(1000);
  EXPECT_DOUBLE_EQ(*context_distance(item, c), 2.0);   // time alone
  c.weights.time = 0.0;
  EXPECT_EQ(context_distance(item, c), std::nullopt);  // weight 0 drops the term
  c.weights.dimensions = {{kHue, 1.0}};
  item.set(kHue, 0.2);
  EXPECT_EQ(context_distance(item, c), std::nullopt);  // the target lacks hue
  c.target.set(kHue, 0.7);
  EXPECT_DOUBLE_EQ(*context_distance(item, c), 0.5);
  c.weights.dimensions = {{kHue, -3.0}};               // negative weights are not used
  EXPECT_EQ(context_distance(item, c), std::nullopt);
}

}  // namespace
}  // namespace cranium

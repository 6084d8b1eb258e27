// ConeTest (physical/sonar_geometry.hpp) against its definition, the angle off the axis.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "physical/sonar_geometry.hpp"

namespace cera::physical {
namespace {

void expect_as_defined(const ConeTest& cone, const Vec2& rel) {
  EXPECT_EQ(cone.outside(rel, rel.norm()), cone.outside_by_angle(rel)) << "rel = (" << rel.x() << ", " << rel.y() << ")";
}

constexpr double kHeadings[] = {0.0, 0.3, -1.2, 0.5 * kPi, -0.5 * kPi, kPi, -kPi + 1e-12, 2.7};

// Points at the cone's edge and a few ulps of angle either side, at several ranges: where
// the products and the angle could part, the angle decides.
TEST(ConeTest, AtTheEdgeTheAngleDecides) {
  for (const double heading : kHeadings) {
    for (const double half : {deg_to_rad(15.0), deg_to_rad(1.0), 1e-10, 0.5 * kPi - 1e-9}) {
      const ConeTest cone(heading, half);
      for (const double range : {0.02, 0.5, 3.0, 5.0}) {
        for (const double side : {-1.0, 1.0}) {
          for (const double nudge : {-1e-7, -1e-12, -1e-15, 0.0, 1e-15, 1e-12, 1e-7}) {
            const double a = heading + side * (half + nudge);
            expect_as_defined(cone, {range * std::cos(a), range * std::sin(a)});
          }
        }
      }
    }
  }
}

TEST(ConeTest, AheadInsideBehindAndDegeneratePoints) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const double heading : kHeadings) {
    const ConeTest cone(heading, deg_to_rad(15.0));
    const Vec2 axis{std::cos(heading), std::sin(heading)};
    EXPECT_FALSE(cone.outside(axis, 1.0));
    EXPECT_TRUE(cone.outside(-axis, 1.0));
    EXPECT_TRUE(cone.outside(Vec2{-axis.y(), axis.x()}, 1.0));  // square to the axis
    for (const Vec2& rel : {Vec2{0.0, 0.0}, Vec2{nan, 0.0}, Vec2{0.0, nan}, Vec2(-axis), axis}) expect_as_defined(cone, rel);
  }
  // half angles the products do not take (none, a right angle or more): the angle alone
  for (const double half : {0.0, 0.5 * kPi, 2.0}) {
    const ConeTest cone(0.4, half);
    for (const Vec2& rel : {Vec2{1.0, 0.0}, Vec2{0.0, 1.0}, Vec2{-1.0, 0.1}, Vec2{std::cos(0.4), std::sin(0.4)}}) expect_as_defined(cone, rel);
  }
}

TEST(ConeTest, RandomPointsAsDefined) {
  std::mt19937_64 random(7);
  std::uniform_real_distribution<double> coordinate(-6.0, 6.0), angle(-kPi, kPi), half(0.01, 1.5);
  int inside = 0;
  for (int i = 0; i < 20000; ++i) {
    const ConeTest cone(angle(random), half(random));
    for (int k = 0; k < 10; ++k) {
      const Vec2 rel{coordinate(random), coordinate(random)};
      expect_as_defined(cone, rel);
      inside += cone.outside_by_angle(rel) ? 0 : 1;
    }
  }
  EXPECT_GT(inside, 10000);  // both answers were tested
}

// cone_side (cera/cone_side.hpp), as the occupancy mapper asks it of its box cells: a sure
// answer is the angle's, and only directions within a hair of the edge are left to it.
TEST(ConeSide, SureAnswersAreTheAnglesAndOnlyTheEdgeIsLeft) {
  std::mt19937_64 random(11);
  std::uniform_real_distribution<double> coordinate(-4.0, 4.0), half(0.01, 1.5);
  int edges = 0;
  for (int i = 0; i < 200000; ++i) {
    const double h = half(random), along = coordinate(random), across = coordinate(random);
    const double length = std::hypot(along, across);
    const ConeSide side = cone_side(along, across, length, std::sin(h), std::cos(h));
    const double off = std::abs(std::atan2(across, along));
    if (side == ConeSide::edge) {
      ++edges;
      EXPECT_NEAR(off, h, 1e-8);
    } else {
      EXPECT_EQ(side == ConeSide::outside, off > h) << along << ", " << across << ", half " << h;
    }
  }
  EXPECT_LT(edges, 5);
  const double h = deg_to_rad(15.0);
  EXPECT_EQ(cone_side(std::cos(h), std::sin(h), 1.0, std::sin(h), std::cos(h)), ConeSide::edge);
  EXPECT_EQ(cone_side(-1.0, 0.0, 1.0, std::sin(h), std::cos(h)), ConeSide::outside);
  EXPECT_EQ(cone_side(1.0, 0.0, 1.0, std::sin(h), std::cos(h)), ConeSide::inside);
  EXPECT_EQ(cone_side(0.0, 0.0, 0.0, std::sin(h), std::cos(h)), ConeSide::edge);
}

}  // namespace
}  // namespace cera::physical

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "cera/mission_layer.hpp"
#include "mission_test_support.hpp"

namespace cera {
namespace {

using cranium::type_of;
using test::MissionBench;
using test::sonar_reading;
using test::sonar_scan;


// Occupied evidence per cell on the axis of a 30-degree cone's arc at range r: the configured
// 0.85, shared over the arc's width beyond 3 cells (0.1 m cells).
double arc_share(double r) { return 0.85 * std::min(1.0, 3.0 / (2.0 * deg_to_rad(15) * r / 0.1)); }

class MapperTest : public ::testing::Test {
 protected:
  explicit MapperTest(OccupancyMapperConfig config = {})
      : bench_({type_of<SonarScanPercept>(), type_of<BumperComplexPercept>()}) {
    bench_.add(std::make_unique<OccupancyMapper>(config));
  }

  // Posts one scan at time t and runs a cycle.
  void scan(cranium::TimeMs t, const Pose2& from, std::vector<SonarScanPercept::Reading> readings) {
    bench_.post(sonar_scan(from, std::move(readings)), test::at_index(from.position(), t));
    bench_.run_at(t);
  }
  void scans(int count, const Pose2& from, const std::vector<SonarScanPercept::Reading>& readings) {
    for (int i = 0; i < count; ++i) scan(next_time_ += 600, from, readings);  // each one publishes
  }

  std::shared_ptr<const OccupancyGrid> latest_map() {
    const std::vector<MapPercept> maps = bench_.payloads<MapPercept>();
    return maps.empty() ? nullptr : maps.back().grid;
  }
  static float at(const OccupancyGrid& g, const Vec2& p) {
    const std::optional<GridCell> c = g.cell_at(p);
    EXPECT_TRUE(c) << "point off the map";
    return c ? g.log_odds(*c) : 0.0f;
  }
  // The point `d` metres along transducer k's axis, for a robot at `robot`.
  static Vec2 along(const Pose2& robot, int k, double d) {
    const SonarScanPercept::Reading r = sonar_reading(k, 1.0);
    return robot.to_parent(r.sensor_position + d * unit(r.sensor_heading));
  }

  MissionBench bench_;
  cranium::TimeMs next_time_ = 0;
};

TEST_F(MapperTest, AReadingFreesTheConeBeforeTheRangeAndOccupiesTheArc) {
  scans(1, {}, {sonar_reading(3, 2.0)});
  const auto g = latest_map();
  ASSERT_TRUE(g);
  EXPECT_FLOAT_EQ(at(*g, along({}, 3, 1.0)), -0.4f);
  EXPECT_FLOAT_EQ(at(*g, along({}, 3, 1.8)), -0.4f);
  EXPECT_NEAR(at(*g, along({}, 3, 2.0)), arc_share(2.0), 0.01);  // on the axis: full angular weight
  EXPECT_FLOAT_EQ(at(*g, along({}, 3, 2.5)), 0.0f);  // beyond the echo
  // Off the cone (transducer 3 points at 10 degrees; 45 degrees is outside its 15-degree half cone).
  EXPECT_FLOAT_EQ(at(*g, Vec2{0.166, 0.027} + 1.0 * unit(deg_to_rad(45))), 0.0f);
  // The arc spans the cone: near its edge too, with less weight than on the axis.
  const Vec2 edge = Vec2{0.166, 0.027} + 2.0 * unit(deg_to_rad(10 + 12));
  EXPECT_GT(at(*g, edge), 0.5 * arc_share(2.0) - 1e-6);
  EXPECT_LT(at(*g, edge), at(*g, along({}, 3, 2.0)));
}

TEST_F(MapperTest, ANoEchoReadingFreesNothing) {
  // No echo: open space, specular loss, an absorbing surface or a dead transducer alike.
  scans(5, {}, {sonar_reading(3, kInf)});
  const auto g = latest_map();
  EXPECT_FLOAT_EQ(at(*g, along({}, 3, 1.0)), 0.0f);
  EXPECT_FLOAT_EQ(at(*g, along({}, 3, 3.8)), 0.0f);
  // free evidence only under the robot's own body (the footprint: 0.26 m ahead and behind, 0.2 m aside)
  for (int y = 0; y < g->height(); ++y) {
    for (int x = 0; x < g->width(); ++x) {
      if (g->log_odds({x, y}) >= 0.0f) continue;
      const Vec2 c = g->center_of({x, y});
      EXPECT_TRUE(std::abs(c.x()) <= 0.3 && std::abs(c.y()) <= 0.25) << "freed at " << c.transpose();
    }
  }
}

TEST_F(MapperTest, AnEchoAtTheMaximumRangeIsTakenAsNoEcho) {
  scans(5, {}, {sonar_reading(3, 5.0)});  // the spurious max-range return of a real sonar
  const auto g = latest_map();
  EXPECT_FLOAT_EQ(at(*g, along({}, 3, 1.0)), 0.0f);
  EXPECT_FLOAT_EQ(at(*g, along({}, 3, 3.8)), 0.0f);
}

class ShortNoEchoRangeMapperTest : public MapperTest {
 protected:
  static OccupancyMapperConfig config() {
    OccupancyMapperConfig c;
    c.no_echo_free_range_m = 1.0;
    return c;
  }
  ShortNoEchoRangeMapperTest() : MapperTest(config()) {}
};

TEST_F(ShortNoEchoRangeMapperTest, ANoEchoReadingFreesOnlyTheConfiguredRange) {
  scans(1, {}, {sonar_reading(3, kInf)});
  const auto g = latest_map();
  EXPECT_FLOAT_EQ(at(*g, along({}, 3, 0.8)), -0.4f);
  EXPECT_FLOAT_EQ(at(*g, along({}, 3, 1.3)), 0.0f);
  for (float l : g->raw()) EXPECT_LE(l, 0.0f);
}

TEST_F(MapperTest, NoCellBehindAWallAnEchoHasShownBecomesFree) {
  // A wall at 2 m along transducer 3, seen many times...
  scans(30, {}, {sonar_reading(3, 2.0)});
  const float wall_before = at(*latest_map(), along({}, 3, 2.0));
  ASSERT_TRUE(latest_map()->is_occupied(*latest_map()->cell_at(along({}, 3, 2.0))));
  // ...then readings through it: a far echo along the same axis and, at an angle, from the
  // neighbouring transducer whose cone also crosses the wall.
  scans(10, {}, {sonar_reading(3, 4.6), sonar_reading(2, 4.6)});
  const auto g = latest_map();
  EXPECT_FLOAT_EQ(at(*g, along({}, 3, 3.0)), 0.0f);  // behind the wall: never seen
  EXPECT_FLOAT_EQ(at(*g, along({}, 3, 3.8)), 0.0f);
  EXPECT_LT(at(*g, along({}, 3, 1.0)), -3.0f);         // before it: free
  // the wall's own cell takes the far echoes' free evidence (an obstacle that moved away fades)
  EXPECT_LT(at(*g, along({}, 3, 2.0)), wall_before);
}

TEST_F(MapperTest, EchoesBeyondTheMappingRangeOnlyFreeSpace) {
  scans(1, {}, {sonar_reading(3, 4.6)});
  const auto g = latest_map();
  EXPECT_FLOAT_EQ(at(*g, along({}, 3, 3.8)), -0.4f);
  EXPECT_FLOAT_EQ(at(*g, along({}, 3, 4.6)), 0.0f);
  for (float l : g->raw()) EXPECT_LE(l, 0.0f);
}

TEST_F(MapperTest, ANearEchoCountsMoreOnItsNarrowArcThanAFarOneOnItsWideArc) {
  scans(1, {}, {sonar_reading(3, 0.5), sonar_reading(0, 3.0)});
  const auto g = latest_map();
  // An arc under 3 cells wide: the full evidence, but for the angular weight (this cell's centre
  // is a few degrees off the axis).
  EXPECT_GT(at(*g, along({}, 3, 0.5)), 0.7f);
  EXPECT_LE(at(*g, along({}, 3, 0.5)), 0.85f);
  EXPECT_NEAR(at(*g, along({}, 0, 3.0)), arc_share(3.0), 0.01);
  EXPECT_LT(arc_share(3.0), 0.2);
}

TEST_F(MapperTest, KnownFreeCellsOnAnArcAreNotBlamedForItsEcho) {
  // Sonar 3 (10 degrees) sees far through an opening; then sonar 4 (-10 degrees) hears a jamb at
  // 2 m, its arc reaching over the cells sonar 3 saw through.
  scans(10, {}, {sonar_reading(3, 4.6)});
  const Vec2 seen_through = Vec2{0.166, -0.027} + 2.0 * unit(deg_to_rad(3));
  const float before = at(*latest_map(), seen_through);
  ASSERT_LT(before, -3.0f);
  scans(1, {}, {sonar_reading(4, 2.0)});
  const auto g = latest_map();
  EXPECT_FLOAT_EQ(at(*g, seen_through), before);  // still free: something else echoed
  EXPECT_GT(at(*g, along({}, 4, 2.0)), 0.1f);      // the unknown part of the arc takes the blame
}

TEST_F(MapperTest, AnEchoThatCellsKnownOccupiedExplainBlamesNoOtherCellOnItsArc) {
  // A jamb seen head-on, 2 m along transducer 3...
  scans(5, {}, {sonar_reading(3, 2.0)});
  const GridCell jamb = *latest_map()->cell_at(along({}, 3, 2.0));
  ASSERT_TRUE(latest_map()->is_occupied(jamb));
  // ...then, the robot turned 12 degrees right, the same transducer aimed past it into the
  // opening beside it: the jamb, near the cone's edge, is the nearest echo.
  const Pose2 turned{0.0, 0.0, deg_to_rad(-12)};
  const SonarScanPercept::Reading mount = sonar_reading(3, 1.0);
  const Pose2 sensor = turned.compose({mount.sensor_position.x(), mount.sensor_position.y(), mount.sensor_heading});
  const double range = (latest_map()->center_of(jamb) - sensor.position()).norm();
  const Vec2 opening = sensor.position() + range * unit(sensor.theta - deg_to_rad(5));  // on the arc
  ASSERT_FLOAT_EQ(at(*latest_map(), opening), 0.0f);
  const float jamb_before = latest_map()->log_odds(jamb);
  scans(10, turned, {sonar_reading(3, range)});
  const auto g = latest_map();
  EXPECT_FLOAT_EQ(at(*g, opening), 0.0f);  // the opening stays unknown: the jamb explains the echo
  EXPECT_GT(g->log_odds(jamb), jamb_before);  // and takes the evidence
  EXPECT_LT(at(*g, sensor.position() + 1.0 * unit(sensor.theta - deg_to_rad(5))), -3.0f);  // in front: free
}

// Transducer 3's sensor pose for a robot at `robot`, and the robot pose that puts it at `sensor`.
Pose2 sensor_of(const Pose2& robot) {
  const SonarScanPercept::Reading mount = sonar_reading(3, 1.0);
  return robot.compose({mount.sensor_position.x(), mount.sensor_position.y(), mount.sensor_heading});
}
Pose2 robot_for(const Pose2& sensor) {
  const SonarScanPercept::Reading mount = sonar_reading(3, 1.0);
  const double theta = sensor.theta - mount.sensor_heading;
  const Vec2 p = sensor.position() - Pose2{0.0, 0.0, theta}.to_parent(mount.sensor_position);
  return {p.x(), p.y(), theta};
}

class MapperPatchTest : public MapperTest {
 protected:
  // Makes the map hold occupied a patch of wall at `point`: transducer 3 hears it head-on from
  // 0.5 m, along `heading` (a narrow arc: a few cells).
  void patch(const Vec2& point, double heading) {
    scans(5, robot_for({point.x() - 0.5 * std::cos(heading), point.y() - 0.5 * std::sin(heading), heading}),
          {sonar_reading(3, 0.5)});
    ASSERT_TRUE(latest_map()->is_occupied(*latest_map()->cell_at(point)));
  }
};

TEST_F(MapperPatchTest, AnEchoExplainedByKnownCellsOnBothSidesOfAShortGapBlamesTheGapToo) {
  // Two patches of a wall are known, 8 degrees either side of transducer 3's axis at 2 m (0.56 m
  // apart, the opening between them narrower than a doorway); the wall between them is unknown.
  const Pose2 far = sensor_of({});
  const double r = 2.0;
  for (double side : {-1.0, 1.0}) patch(far.position() + r * unit(far.theta + side * deg_to_rad(8)), far.theta + side * deg_to_rad(8));
  const Vec2 gap = far.position() + r * unit(far.theta);
  const Vec2 beyond = far.position() + r * unit(far.theta + deg_to_rad(13));  // on the arc, outside both
  ASSERT_FLOAT_EQ(at(*latest_map(), gap), 0.0f);
  ASSERT_FLOAT_EQ(at(*latest_map(), beyond), 0.0f);
  // Every echo from the wall is explained by the patches; the cells between them take a share.
  scans(10, {}, {sonar_reading(3, r)});
  const auto g = latest_map();
  EXPECT_TRUE(g->is_occupied(*g->cell_at(gap)));
  EXPECT_FLOAT_EQ(at(*g, beyond), 0.0f);  // not between two known cells: as before, none
}

TEST_F(MapperPatchTest, AnEchoExplainedByTheTwoJambsOfADoorwayLeavesTheOpeningAlone) {
  // The jambs of a doorway 1 m wide, both on the arc of a reading at 3.5 m, 11 degrees either side.
  const Pose2 far = sensor_of({});
  const double r = 3.5;
  std::vector<GridCell> jambs;
  for (double side : {-1.0, 1.0}) {
    const Vec2 jamb = far.position() + r * unit(far.theta + side * deg_to_rad(11));
    patch(jamb, far.theta + side * deg_to_rad(11));
    jambs.push_back(*latest_map()->cell_at(jamb));
  }
  const Vec2 opening = far.position() + r * unit(far.theta);
  ASSERT_FLOAT_EQ(at(*latest_map(), opening), 0.0f);
  const float jamb_before = latest_map()->log_odds(jambs[0]);
  scans(10, {}, {sonar_reading(3, r)});
  const auto g = latest_map();
  EXPECT_FLOAT_EQ(at(*g, opening), 0.0f);  // too wide to be a gap in a wall
  EXPECT_FLOAT_EQ(at(*g, far.position() + r * unit(far.theta + deg_to_rad(5))), 0.0f);
  EXPECT_GT(g->log_odds(jambs[0]), jamb_before);  // the jambs explain the echo
}

TEST_F(MapperPatchTest, ABridgedCellTakesAFreeReadingsWorthOfEvidenceNotAnEchos) {
  // The two patches of the short gap above; one echo from the wall at 2 m. The cells between the
  // patches were not heard, only inferred: each takes the free evidence's size (0.4, spread over
  // the arc as an echo's 0.85 is), so one reading that sees through a bridged cell undoes it.
  const Pose2 far = sensor_of({});
  const double r = 2.0;
  for (double side : {-1.0, 1.0}) patch(far.position() + r * unit(far.theta + side * deg_to_rad(8)), far.theta + side * deg_to_rad(8));
  const Vec2 gap = far.position() + r * unit(far.theta);
  ASSERT_FLOAT_EQ(at(*latest_map(), gap), 0.0f);
  scans(1, {}, {sonar_reading(3, r)});
  const double spread = arc_share(r) / 0.85;
  EXPECT_NEAR(at(*latest_map(), gap), 0.4 * spread, 0.01);  // on the axis: full angular weight
  EXPECT_LT(at(*latest_map(), gap), 0.5 * arc_share(r));     // an explaining cell on the axis would take arc_share
}

TEST_F(MapperPatchTest, NoBridgeSpansACellKnownFree) {
  // Two patches 10 degrees either side of the axis at 2 m (0.69 m apart), and a reading from
  // close by has seen through the line between them 4 degrees off the axis: an opening (or two
  // walls meeting in a corner behind it), not a wall; the unknown cell on the axis is not bridged.
  const Pose2 far = sensor_of({});
  const double r = 2.0;
  for (double side : {-1.0, 1.0}) patch(far.position() + r * unit(far.theta + side * deg_to_rad(10)), far.theta + side * deg_to_rad(10));
  const double through = far.theta + deg_to_rad(4);
  const Vec2 seen = far.position() + r * unit(through);
  // Transducer 3 from 0.3 m before it, along the same bearing, hears something 0.3 m beyond it.
  scans(5, robot_for({seen.x() - 0.3 * std::cos(through), seen.y() - 0.3 * std::sin(through), through}), {sonar_reading(3, 0.6)});
  ASSERT_TRUE(latest_map()->is_free(*latest_map()->cell_at(seen)));
  const Vec2 gap = far.position() + r * unit(far.theta);
  ASSERT_FLOAT_EQ(at(*latest_map(), gap), 0.0f);  // the close cone is narrow there: the gap is still unknown
  scans(10, {}, {sonar_reading(3, r)});
  EXPECT_FLOAT_EQ(at(*latest_map(), gap), 0.0f);
  EXPECT_TRUE(latest_map()->is_free(*latest_map()->cell_at(seen)));  // not blamed either
}

TEST_F(MapperTest, AnEchoFromAnArcKnownToBeFreeUpdatesTheMap) {
  // Everything on the arc was free; now something is there (a door closed): all of it takes a share.
  scans(10, {}, {sonar_reading(3, 4.6)});
  const float before = at(*latest_map(), along({}, 3, 2.0));
  scans(1, {}, {sonar_reading(3, 2.0)});
  EXPECT_NEAR(at(*latest_map(), along({}, 3, 2.0)), before + arc_share(2.0), 0.01);
}

TEST_F(MapperTest, RepeatedReadingsConvergeToKnownCells) {
  scans(30, {}, {sonar_reading(3, 2.0)});
  const auto g = latest_map();
  const GridCell wall = *g->cell_at(along({}, 3, 2.0));
  const GridCell space = *g->cell_at(along({}, 3, 1.0));
  EXPECT_FLOAT_EQ(g->log_odds(wall), 6.0f);
  EXPECT_FLOAT_EQ(g->log_odds(space), -6.0f);
  EXPECT_TRUE(g->is_occupied(wall));
  EXPECT_TRUE(g->is_free(space));
}

TEST_F(MapperTest, CellsUnderTheFootprintAreFree) {
  const Pose2 robot{1.0, -1.0, deg_to_rad(30)};
  scans(3, robot, {});
  const auto g = latest_map();
  EXPECT_TRUE(g->is_free(*g->cell_at(robot.position())));
  EXPECT_TRUE(g->is_free(*g->cell_at(robot.to_parent({0.15, 0.1}))));
  EXPECT_TRUE(g->is_free(*g->cell_at(robot.to_parent({-0.15, -0.1}))));
  EXPECT_TRUE(g->is_unknown(*g->cell_at(robot.to_parent({0.45, 0.0}))));
  EXPECT_TRUE(g->is_unknown(*g->cell_at(robot.to_parent({0.0, 0.35}))));
}

TEST_F(MapperTest, TheSensorPoseIsTheRobotPoseComposedWithTheTransducerMounting) {
  // Facing +y, the left sonar (mounted at (0.069, 0.136), heading 90 degrees) looks along -x.
  const Pose2 robot{1.0, 2.0, deg_to_rad(90)};
  scans(1, robot, {sonar_reading(0, 1.5)});
  const auto g = latest_map();
  const Vec2 sensor{1.0 - 0.136, 2.0 + 0.069};
  EXPECT_NEAR(at(*g, sensor + Vec2{-1.5, 0.0}), arc_share(1.5), 0.01);
  EXPECT_FLOAT_EQ(at(*g, sensor + Vec2{-0.8, 0.0}), -0.4f);
  EXPECT_FLOAT_EQ(at(*g, sensor + Vec2{1.5, 0.0}), 0.0f);
  EXPECT_FLOAT_EQ(at(*g, sensor + Vec2{0.0, 1.5}), 0.0f);
}

TEST_F(MapperTest, ABumperContactMarksItsPlaceOccupiedAndSonarCannotClearIt) {
  BumperComplexPercept bump;
  bump.panels = {2};
  bump.front = true;
  bump.left_angle = deg_to_rad(10);
  bump.right_angle = deg_to_rad(-10);
  cranium::PostOptions o;
  o.index.add_referent({0.26, 0.0, 0.0})
      .add_referent(to_referent(0.26 * unit(deg_to_rad(10))))
      .add_referent(to_referent(0.26 * unit(deg_to_rad(-10))))
      .set_time(100);
  bench_.post(bump, o);
  bench_.run_at(100);
  const Vec2 contact{0.36, 0.0};  // one cell beyond the bumper
  EXPECT_TRUE(latest_map()->is_occupied(*latest_map()->cell_at(contact)));

  // Sonar saying "nothing there" does not overrule touch...
  scans(20, {}, {sonar_reading(3, 4.6), sonar_reading(4, 4.6)});
  EXPECT_TRUE(latest_map()->is_occupied(*latest_map()->cell_at(contact)));
  // ...but the robot's own body standing there does.
  scans(1, {0.3, 0.0, 0.0}, {});
  scans(20, {}, {sonar_reading(3, 4.6), sonar_reading(4, 4.6)});
  EXPECT_TRUE(latest_map()->is_free(*latest_map()->cell_at(contact)));
}

TEST_F(MapperTest, ARearBumperContactIsBehindTheRobot) {
  BumperComplexPercept bump;
  bump.panels = {7};
  bump.front = false;
  bump.left_angle = deg_to_rad(-170);
  bump.right_angle = deg_to_rad(170);  // counter-clockwise from right to left, through 180
  bench_.post(bump, test::at_index({-0.26, 0.0}, 50));
  bench_.run_at(50);
  const auto g = latest_map();
  EXPECT_TRUE(g->is_occupied(*g->cell_at({-0.36, 0.0})));
  EXPECT_TRUE(g->is_unknown(*g->cell_at({0.36, 0.0})));
}

TEST_F(MapperTest, PublishesASnapshotEveryPeriod) {
  for (cranium::TimeMs t = 0; t <= 2000; t += 40) scan(t, {}, {sonar_reading(3, 2.0)});
  const std::vector<cranium::ItemView> maps = bench_.items<MapPercept>();
  ASSERT_EQ(maps.size(), 4u);  // at 0, 520, 1040 and 1560 ms
  for (std::size_t i = 1; i < maps.size(); ++i) {
    const cranium::TimeMs gap = maps[i]->created_ms - maps[i - 1]->created_ms;
    EXPECT_GE(gap, 500);
    EXPECT_LT(gap, 540);
  }
}

// The snapshot crop with a 3 m margin (the default margin is 30 m for now: issue 4 note).
OccupancyMapperConfig cropped_config() {
  OccupancyMapperConfig c;
  c.snapshot_margin_m = 3.0;
  return c;
}
class CroppedMapperTest : public MapperTest {
 protected:
  CroppedMapperTest() : MapperTest(cropped_config()) {}
};

TEST_F(CroppedMapperTest, TheMapPerceptIsIndexedAtTheRobotAndCountsKnownFreeArea) {
  const Pose2 robot{0.5, 0.25, 0.0};
  scans(3, robot, {sonar_reading(3, 2.0)});
  const cranium::ItemView map = bench_.items<MapPercept>().back();
  const MapPercept& m = map->as<MapPercept>();
  ASSERT_TRUE(map->index.primary());
  EXPECT_DOUBLE_EQ(map->index.primary()->x, 0.5);
  EXPECT_DOUBLE_EQ(map->index.primary()->y, 0.25);
  EXPECT_EQ(map->index.time(), map->created_ms);
  EXPECT_DOUBLE_EQ(m.robot.x, 0.5);
  EXPECT_GT(m.known_free_m2, 0.1);
  EXPECT_DOUBLE_EQ(m.known_free_m2, m.grid->known_free_area_m2());
  // the snapshot is the sensed part of the 40 m map (centred on the start pose) with a 3 m
  // margin: a few metres across, not 400 cells; points map to the same places
  EXPECT_LT(m.grid->width(), 120);
  EXPECT_LT(m.grid->height(), 120);
  const std::optional<GridCell> start = m.grid->cell_at({0.05, 0.05});
  ASSERT_TRUE(start);
  EXPECT_NEAR(m.grid->center_of(*start).x(), 0.05, 1e-9);
  EXPECT_NEAR(m.grid->center_of(*start).y(), 0.05, 1e-9);
  EXPECT_TRUE(m.grid->cell_at({-2.5, -2.5}));   // the margin around the robot's body
  EXPECT_FALSE(m.grid->cell_at({-15.0, 0.0}));  // beyond it: not in the snapshot
}

TEST_F(MapperTest, SnapshotsAreImmutable) {
  scans(1, {}, {sonar_reading(3, 2.0)});
  const std::shared_ptr<const OccupancyGrid> first = latest_map();
  const std::vector<float> before = first->raw();
  scans(5, {}, {sonar_reading(3, 2.0), sonar_reading(0, 1.0)});
  const std::shared_ptr<const OccupancyGrid> last = latest_map();
  EXPECT_NE(first.get(), last.get());
  EXPECT_EQ(first->raw(), before);   // the mapper's later updates did not reach the old snapshot
  EXPECT_NE(last->raw(), before);
}

TEST(OccupancyMapper, RejectsBadConfig) {
  EXPECT_THROW(OccupancyMapper([] {
                 OccupancyMapperConfig c;
                 c.no_echo_free_range_m = -1.0;
                 return c;
               }()),
               std::invalid_argument);
  const auto with = [](auto change) {
    OccupancyMapperConfig c;
    change(c);
    return c;
  };
  EXPECT_THROW(OccupancyMapper(with([](auto& c) { c.resolution_m = 0.0; })), std::invalid_argument);
  EXPECT_THROW(OccupancyMapper(with([](auto& c) { c.size_m = -4.0; })), std::invalid_argument);
  EXPECT_THROW(OccupancyMapper(with([](auto& c) { c.free_log_odds = 0.4; })), std::invalid_argument);
  EXPECT_THROW(OccupancyMapper(with([](auto& c) { c.occupied_log_odds = -1.0; })), std::invalid_argument);
  EXPECT_THROW(OccupancyMapper(with([](auto& c) { c.arc_thickness_m = 0.0; })), std::invalid_argument);
  EXPECT_THROW(OccupancyMapper(with([](auto& c) { c.max_mapping_range_m = std::nan(""); })), std::invalid_argument);
  EXPECT_THROW(OccupancyMapper(with([](auto& c) { c.free_probability = 0.6; })), std::invalid_argument);
  EXPECT_THROW(OccupancyMapper(with([](auto& c) { c.publish_period_ms = -1; })), std::invalid_argument);
}

TEST_F(MapperTest, IgnoresReadingsItCannotPlace) {
  SonarScanPercept::Reading nan_range = sonar_reading(3, std::nan(""));
  SonarScanPercept::Reading negative = sonar_reading(4, -1.0);
  SonarScanPercept::Reading bad_cone = sonar_reading(2, 1.0);
  bad_cone.cone_half_angle = std::nan("");
  scans(1, {}, {nan_range, negative, bad_cone});
  const auto g = latest_map();
  // Only the footprint was freed.
  EXPECT_EQ(g->free_cell_count(), 0u);  // one reading of -0.4 is not yet "free"
  std::size_t touched = 0;
  for (float l : g->raw()) touched += l != 0.0f;
  EXPECT_LE(touched, 30u);
}

}  // namespace
}  // namespace cera

// The physical workspace under a flood: sonar echoes at 100 times the normal rate (normal: a scan
// of 8 echoes every 40 ms), posted through the agent's public workspace on top of the sonar
// service's own scans. The workspace must stay within its capacity by dropping its
// lowest-activation items and counting them, and the bump reflex (loop a) must still answer a
// press with an evasive motor command within 20 ms of simulated time.
#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <optional>

#include "cera/agent.hpp"
#include "cera/percepts.hpp"
#include "cranium/random.hpp"
#include "overload_fakes.hpp"

namespace {

using cera::TimeMs;
using overload_test::FakeBumper;
using overload_test::FakeOdometry;
using overload_test::FakeSonar;
using overload_test::RecordingMotor;

constexpr TimeMs kCycleMs = 10;
constexpr TimeMs kScanPeriodMs = 40;
constexpr int kEchoesPerScan = 8;
constexpr int kFloodFactor = 100;
// 100 x (8 echoes / 40 ms) = 200 echoes in every 10 ms cycle
constexpr int kFloodPerCycle = kFloodFactor * kEchoesPerScan * kCycleMs / kScanPeriodMs;
constexpr std::uint64_t kMarkedScan = 1u << 30;  // the scan number of the test's own high-salience echoes

class FloodedAgent {
 public:
  explicit FloodedAgent(int workers) : rng_(cranium::Random(2026).stream("flood")) {
    cera::ModelParams params;
    cera::CeraConfig config;
    config.workers = workers;
    agent_ = std::make_unique<cera::CeraAgent>(
        cera::SensoryMotorServices{sonar, bumper, odometry, motor}, config,
        cera::ModelRegistry::builtin().create("curiosity", params, cranium::Random(2026).stream("model")), nullptr);
  }

  cera::CeraAgent& agent() { return *agent_; }
  cranium::Workspace& physical() { return agent_->physical_workspace(); }

  // One cycle at `now`: the services' normal readings, plus `flood` extra echoes posted
  // straight into the physical workspace at low salience.
  void cycle(TimeMs now, int flood) {
    odometry.at(now);
    if (now % kScanPeriodMs == 0) sonar.scan(now, 3.0);
    for (int i = 0; i < flood; ++i) {
      const std::uint64_t scan = flood_scan_ + static_cast<std::uint64_t>(i / kEchoesPerScan);
      post_echo(now, scan, i % kEchoesPerScan, rng_.uniform(0.3, 4.8), 0.1);
    }
    flood_scan_ += static_cast<std::uint64_t>(flood / kEchoesPerScan);
    agent_->cycle(now);
  }

  void post_echo(TimeMs now, std::uint64_t scan, int transducer, double range_m, double salience) {
    cera::RawSonarEcho echo;
    echo.transducer = transducer;
    echo.range_m = range_m;
    echo.time_ms = now;
    echo.scan = scan;
    cranium::PostOptions options;
    options.index.set_time(now);
    options.salience = salience;
    physical().post(std::move(echo), std::move(options));
  }

  FakeSonar sonar;
  FakeBumper bumper;
  FakeOdometry odometry;
  RecordingMotor motor;

 private:
  cranium::Random rng_;
  std::uint64_t flood_scan_ = 1u << 20;
  std::unique_ptr<cera::CeraAgent> agent_;
};

// Cycles from `from_ms` to `to_ms` with `flood` extra echoes each; the most live items seen.
std::size_t peak_live_items(FloodedAgent& robot, TimeMs from_ms, TimeMs to_ms, int flood) {
  std::size_t peak = 0;
  for (TimeMs t = from_ms; t < to_ms; t += kCycleMs) {
    robot.cycle(t, flood);
    peak = std::max(peak, robot.physical().stats().live_items);
  }
  return peak;
}

TEST(Flood, NormalRateNeedsNoDrops) {
  FloodedAgent robot(1);
  peak_live_items(robot, 0, 3000, 0);
  EXPECT_EQ(robot.agent().counts().physical.evicted, 0u);
}

TEST(Flood, LiveItemsStayUnderCapacityAndDropsAreCounted) {
  FloodedAgent robot(1);
  const std::size_t capacity = robot.physical().params().capacity;
  // 3 s of flood: 60000 echoes, each alive for item_ttl_ms (3 s) unless dropped
  ASSERT_GT(static_cast<std::size_t>(kFloodPerCycle) * 300, capacity);
  const std::size_t peak = peak_live_items(robot, 0, 3000, kFloodPerCycle);
  EXPECT_LE(peak, capacity);
  const cera::AgentCounts counts = robot.agent().counts();
  EXPECT_GE(counts.physical.posted, static_cast<std::uint64_t>(kFloodPerCycle) * 300);
  // what was posted is live, expired or dropped for capacity
  EXPECT_GT(counts.physical.evicted, static_cast<std::uint64_t>(kFloodPerCycle) * 300 - capacity - counts.physical.expired);
}

TEST(Flood, DropsTheLowestActivationItemsFirst) {
  FloodedAgent robot(1);
  peak_live_items(robot, 0, 1000, kFloodPerCycle);  // at capacity, dropping
  for (int i = 0; i < kEchoesPerScan; ++i) robot.post_echo(1000, kMarkedScan, i, 2.5, 1.0);
  const std::uint64_t evicted_before = robot.agent().counts().physical.evicted;
  peak_live_items(robot, 1000, 1300, kFloodPerCycle);
  EXPECT_GT(robot.agent().counts().physical.evicted, evicted_before + kFloodPerCycle * 20);
  int marked_alive = 0;
  double lowest = 1.0;
  for (const cranium::ItemView& v : robot.physical().items(cranium::type_of<cera::RawSonarEcho>())) {
    if (v->as<cera::RawSonarEcho>().scan == kMarkedScan) ++marked_alive;
    lowest = std::min(lowest, v.activation);
  }
  EXPECT_EQ(marked_alive, kEchoesPerScan) << "high-activation echoes were dropped before the flood's";
  EXPECT_LT(lowest, 0.5);
}

// The press's answer: the first motor command naming the press as its stimulus.
std::optional<cera::MotorCommand> answer_to(const RecordingMotor& motor, TimeMs press_ms) {
  for (const cera::MotorCommand& c : motor.commands) {
    if (c.stimulus_ms == press_ms) return c;
  }
  return std::nullopt;
}

void expect_evasion_within_20ms(int workers) {
  FloodedAgent robot(workers);
  peak_live_items(robot, 0, 2000, kFloodPerCycle);
  ASSERT_GT(robot.agent().counts().physical.evicted, 0u) << "the flood did not fill the workspace";
  constexpr TimeMs kPressMs = 2000;
  robot.bumper.set(2, true, kPressMs);  // the front centre panel
  peak_live_items(robot, kPressMs, kPressMs + 100, kFloodPerCycle);
  const std::optional<cera::MotorCommand> answer = answer_to(robot.motor, kPressMs);
  ASSERT_TRUE(answer) << "no motor command answered the bump";
  EXPECT_LE(answer->issued_ms - kPressMs, 20);
  EXPECT_LT(answer->v, 0.0) << "a front bump must back away";
}

TEST(Flood, BumpReflexAnswersWithin20MsOnTheCallersThread) { expect_evasion_within_20ms(0); }
TEST(Flood, BumpReflexAnswersWithin20MsOnAWorker) { expect_evasion_within_20ms(1); }

}  // namespace

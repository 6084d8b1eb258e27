#include "render/frame_schedule.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

namespace render {
namespace {

TEST(FrameSchedule, GivesOneFrameAtEachMultipleOfThePeriod) {
  FrameSchedule schedule(30.0);
  std::vector<double> times;
  double t = 0.0;
  for (int step = 0; step <= 5000; ++step, t += 0.002) {  // 10 s of 2 ms physics steps, summed
    if (schedule.due(t)) times.push_back(t);
  }
  ASSERT_EQ(times.size(), 301u);  // t = 0, 1/30, ..., 10
  EXPECT_EQ(schedule.frames_due_so_far(), 301);
  for (std::size_t k = 0; k < times.size(); ++k) {
    EXPECT_GE(times[k] + 1e-6, k / 30.0) << "frame " << k;
    EXPECT_LT(times[k], k / 30.0 + 0.002) << "frame " << k;
  }
}

TEST(FrameSchedule, AskingTwiceAtTheSameTimeGivesOneFrame) {
  FrameSchedule schedule(10.0);
  EXPECT_TRUE(schedule.due(0.0));
  EXPECT_FALSE(schedule.due(0.0));
  EXPECT_FALSE(schedule.due(0.05));
  EXPECT_TRUE(schedule.due(0.1));
}

TEST(FrameSchedule, ALongStepGivesOneFrameAndMovesOn) {
  FrameSchedule schedule(10.0);
  EXPECT_TRUE(schedule.due(0.0));
  EXPECT_TRUE(schedule.due(0.55));   // frames 1..5 fell inside one step
  EXPECT_FALSE(schedule.due(0.58));
  EXPECT_TRUE(schedule.due(0.6));
  EXPECT_EQ(schedule.frames_due_so_far(), 3);
}

TEST(FrameSchedule, RejectsBadRates) {
  for (const double fps : {0.0, -30.0, std::nan(""), std::numeric_limits<double>::infinity()}) {
    EXPECT_THROW(FrameSchedule schedule(fps), std::invalid_argument) << fps;
  }
}

}  // namespace
}  // namespace render

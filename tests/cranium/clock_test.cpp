#include <cranium/clock.hpp>
#include <gtest/gtest.h>

#include <stdexcept>

namespace cranium {
namespace {

TEST(AgentClock, StartsAtZeroAndAdvancesToGivenTime) {
  AgentClock clock;
  EXPECT_EQ(clock.now(), 0);
  clock.advance_to(250);
  EXPECT_EQ(clock.now(), 250);
  clock.advance_to(250);  // standing still is allowed
  EXPECT_EQ(clock.now(), 250);
}

TEST(AgentClock, AdvanceByAddsMilliseconds) {
  AgentClock clock;
  clock.advance_by(7);
  clock.advance_by(3);
  EXPECT_EQ(clock.now(), 10);
}

TEST(AgentClock, RefusesToRunBackwards) {
  AgentClock clock;
  clock.advance_to(100);
  EXPECT_THROW(clock.advance_to(99), std::invalid_argument);
  EXPECT_THROW(clock.advance_by(-1), std::invalid_argument);
  EXPECT_EQ(clock.now(), 100);
  try {
    clock.advance_to(5);
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("5 ms"), std::string::npos) << e.what();
  }
}

TEST(AgentClock, SecondsConvertAtMillisecondResolution) {
  EXPECT_EQ(AgentClock::from_seconds(1.5), 1500);
  EXPECT_EQ(AgentClock::from_seconds(0.0004), 0);
  EXPECT_EQ(AgentClock::from_seconds(0.0006), 1);
  EXPECT_DOUBLE_EQ(AgentClock::to_seconds(2500), 2.5);
}

}  // namespace
}  // namespace cranium

// Bumper contact episodes: one per contact, chatter bridged, durations, press times.
#include <gtest/gtest.h>

#include "experiments/metrics.hpp"

namespace experiments {
namespace {

std::vector<bool> panels(std::initializer_list<int> pressed) {
  std::vector<bool> p(10, false);
  for (int i : pressed) p[static_cast<std::size_t>(i)] = true;
  return p;
}

// Holds `state` from `from` to `to` (exclusive) in 2 ms steps.
void hold(ContactEpisodes& e, TimeMs from, TimeMs to, const std::vector<bool>& state) {
  for (TimeMs t = from; t < to; t += 2) e.observe(t, state);
}

TEST(ContactEpisodes, NoContactIsNoEpisode) {
  ContactEpisodes e;
  hold(e, 0, 1000, panels({}));
  e.finish(1000);
  EXPECT_EQ(e.count(), 0);
  EXPECT_EQ(e.max_duration_ms(), 0);
  EXPECT_TRUE(e.press_times().empty());
}

TEST(ContactEpisodes, APressAndItsReleaseAreOneEpisodeLastingFromPressToRelease) {
  ContactEpisodes e;
  hold(e, 0, 100, panels({}));
  hold(e, 100, 340, panels({2}));
  hold(e, 340, 1000, panels({}));
  e.finish(1000);
  EXPECT_EQ(e.count(), 1);
  EXPECT_EQ(e.max_duration_ms(), 240);
  EXPECT_EQ(e.press_times(), (std::vector<TimeMs>{100}));
}

TEST(ContactEpisodes, ChatterShorterThanTheBridgeStaysOneEpisode) {
  ContactEpisodes e(100);
  hold(e, 0, 100, panels({}));
  hold(e, 100, 200, panels({1}));
  hold(e, 200, 260, panels({}));      // 60 ms released
  hold(e, 260, 400, panels({1, 2}));  // pressed again
  hold(e, 400, 1000, panels({}));
  e.finish(1000);
  EXPECT_EQ(e.count(), 1);
  EXPECT_EQ(e.max_duration_ms(), 300);
  EXPECT_EQ(e.press_times(), (std::vector<TimeMs>{100, 260}));  // each a stimulus of its own
}

TEST(ContactEpisodes, ReleasesAsLongAsTheBridgeSeparateEpisodes) {
  ContactEpisodes e(100);
  hold(e, 0, 50, panels({3}));
  hold(e, 50, 150, panels({}));       // 100 ms released
  hold(e, 150, 400, panels({7}));
  hold(e, 400, 2000, panels({}));
  hold(e, 2000, 2010, panels({0}));
  hold(e, 2010, 2100, panels({}));
  e.finish(2100);
  EXPECT_EQ(e.count(), 3);
  EXPECT_EQ(e.max_duration_ms(), 250);
}

TEST(ContactEpisodes, PanelsPressedTogetherAreOnePressAndMorePanelsJoiningAreAnother) {
  ContactEpisodes e;
  hold(e, 0, 10, panels({}));
  hold(e, 10, 20, panels({1, 2, 3}));
  hold(e, 20, 30, panels({1, 2, 3, 4}));
  hold(e, 30, 40, panels({4}));
  hold(e, 40, 50, panels({}));
  e.finish(50);
  EXPECT_EQ(e.count(), 1);
  EXPECT_EQ(e.press_times(), (std::vector<TimeMs>{10, 20}));
}

TEST(ContactEpisodes, AContactStillOpenEndsAtFinish) {
  ContactEpisodes e;
  hold(e, 0, 500, panels({}));
  hold(e, 500, 1000, panels({5}));
  e.finish(1000);
  EXPECT_EQ(e.count(), 1);
  EXPECT_EQ(e.max_duration_ms(), 500);
}

}  // namespace
}  // namespace experiments

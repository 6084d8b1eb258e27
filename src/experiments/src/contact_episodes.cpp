#include "experiments/metrics.hpp"

#include <algorithm>

namespace experiments {

void ContactEpisodes::observe(TimeMs sensed_ms, const std::vector<bool>& pressed) {
  if (last_.size() != pressed.size()) last_.assign(pressed.size(), false);
  bool any = false, new_press = false;
  for (std::size_t i = 0; i < pressed.size(); ++i) {
    new_press = new_press || (pressed[i] && !last_[i]);
    any = any || pressed[i];
  }
  last_ = pressed;
  if (new_press) press_times_.push_back(sensed_ms);

  if (any && !in_contact_) {
    if (!open_ || sensed_ms - released_ms_ >= bridge_ms_) {
      ++count_;
      start_ms_ = sensed_ms;
    }
    in_contact_ = open_ = true;
  } else if (!any && in_contact_) {
    in_contact_ = false;
    released_ms_ = sensed_ms;
    max_duration_ms_ = std::max(max_duration_ms_, sensed_ms - start_ms_);
  }
}

void ContactEpisodes::finish(TimeMs end_ms) {
  if (!in_contact_) return;
  max_duration_ms_ = std::max(max_duration_ms_, end_ms - start_ms_);
  in_contact_ = false;
  released_ms_ = end_ms;
}

}  // namespace experiments

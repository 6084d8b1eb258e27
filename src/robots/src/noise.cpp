#include "noise_model.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace robots::detail {
namespace {

constexpr double no_echo = std::numeric_limits<double>::infinity();

double slipped(double increment, double scale_error, double slip_sd, double gaussian) {
  return increment * (1.0 + scale_error) + slip_sd * std::sqrt(std::abs(increment)) * gaussian;
}

}  // namespace

bool contains(const std::vector<int>& indices, int index) {
  return std::find(indices.begin(), indices.end(), index) != indices.end();
}

void SonarNoiseModel::apply(std::span<const double> true_ranges, const SonarNoise& noise,
                            const SonarConfig& config, std::span<double> readings) {
  if (last_reported_.size() != true_ranges.size()) last_reported_.assign(true_ranges.size(), no_echo);
  for (std::size_t i = 0; i < true_ranges.size(); ++i) {
    // three draws per reading, always
    const double spurious = rng_.uniform();
    const double dropout = rng_.uniform();
    const double gaussian = rng_.normal();

    const int index = static_cast<int>(i);
    double reading = no_echo;
    if (contains(noise.dead, index)) {
      reading = no_echo;
    } else if (contains(noise.stuck, index)) {
      reading = last_reported_[i];
    } else if (spurious < noise.spurious_max_range_probability) {
      reading = config.max_range;
    } else if (dropout < noise.dropout_probability) {
      reading = no_echo;
    } else if (std::isfinite(true_ranges[i])) {
      reading = true_ranges[i] + noise.bias_m + noise.range_sd_m * gaussian;
      if (reading > config.max_range) reading = no_echo;
      reading = std::max(reading, config.min_range);
    }
    readings[i] = reading;
    last_reported_[i] = reading;
  }
}

std::pair<double, double> OdometryNoiseModel::apply(double left, double right,
                                                    const OdometryNoise& noise) {
  const double g_left = rng_.normal();
  const double g_right = rng_.normal();
  return {slipped(left, noise.left_scale_error, noise.slip_sd_per_sqrt_rad, g_left),
          slipped(right, noise.right_scale_error, noise.slip_sd_per_sqrt_rad, g_right)};
}

}  // namespace robots::detail

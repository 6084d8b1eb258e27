#pragma once
// The noise models of robots/noise.hpp, applied reading by reading. Every reading takes the
// same number of draws from its stream whatever the settings and the outcome, so changing a
// setting mid-episode never shifts later numbers.
#include <span>
#include <vector>

#include "cranium/random.hpp"
#include "robots/noise.hpp"
#include "robots/robot_config.hpp"

namespace robots::detail {

bool contains(const std::vector<int>& indices, int index);

class SonarNoiseModel {
 public:
  explicit SonarNoiseModel(cranium::Random stream) : rng_(stream) {}

  // true_ranges: the nearest echo of each cone (+inf: none). Dead transducers read +inf,
  // stuck ones repeat what they reported last (+inf if nothing yet).
  void apply(std::span<const double> true_ranges, const SonarNoise& noise,
             const SonarConfig& config, std::span<double> readings);

 private:
  cranium::Random rng_;
  std::vector<double> last_reported_;
};

class OdometryNoiseModel {
 public:
  explicit OdometryNoiseModel(cranium::Random stream) : rng_(stream) {}

  // The encoder increments (radians) as reported, left then right.
  std::pair<double, double> apply(double left, double right, const OdometryNoise& noise);

 private:
  cranium::Random rng_;
};

}  // namespace robots::detail

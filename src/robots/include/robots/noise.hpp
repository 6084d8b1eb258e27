#pragma once
// Noise and fault models of the sensors, applied by the services on the physics thread. The
// sonar and the odometry each draw from their own named stream of the episode's
// cranium::Random ("sonar_noise", "odometry_noise"), a fixed number of draws per reading
// whatever the settings, so that the same seed gives the same noise bit for bit and a setting
// changed during an episode (Simulation::set_noise, e.g. from PhysicsLoop::schedule) never
// shifts the numbers a later reading or another sensor sees. Bumper faults are not random.
#include <vector>

namespace robots {

struct SonarNoise {
  double range_sd_m = 0.0;                      // Gaussian noise on each echo's range
  double bias_m = 0.0;                          // added to each echo's range
  double dropout_probability = 0.0;             // an echo is lost: the reading is +infinity
  double spurious_max_range_probability = 0.0;  // the reading is max_range whatever is there
  std::vector<int> dead;                        // transducers that never echo
  std::vector<int> stuck;                       // transducers that repeat their last reading
};

struct BumperNoise {
  std::vector<int> dead_panels;                 // panels (0..9, cera::BumperPanel::index) never pressed
};

// Wheel slip and odometry drift: each encoder increment d (radians) is reported as
// d * (1 + scale_error) + N(0, slip_sd_per_sqrt_rad^2 * |d|), so that the slip variance grows
// with the distance rolled, not with the number of increments.
struct OdometryNoise {
  double left_scale_error = 0.0;
  double right_scale_error = 0.0;
  double slip_sd_per_sqrt_rad = 0.0;
};

struct NoiseConfig {
  SonarNoise sonar;
  BumperNoise bumper;
  OdometryNoise odometry;
};

// Throws std::invalid_argument naming the field (probabilities in [0, 1], deviations >= 0,
// indices in range: 8 transducers, 10 panels).
void validate(const NoiseConfig& noise);

}  // namespace robots

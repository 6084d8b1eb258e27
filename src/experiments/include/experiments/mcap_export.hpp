#pragma once
// An episode's trace as an MCAP file for Foxglove or Lichtblick (`cera export DIR --mcap OUT`).
// Channels (JSON messages, each with a JSON schema; times are simulated time):
//   /robot/ground_truth_pose    foxglove.PoseInFrame, frame "world"  (episode ground_truth lines)
//   /robot/odometry_pose        foxglove.PoseInFrame, frame "odom"   (raw_odometry posts)
//   /robot/sonar                cera.SonarRanges: one per scan        (raw_sonar_echo posts)
//   /robot/bumpers              cera.BumperStates: each change        (raw_bumper_contact posts)
//   /core/attention             cera.Attention: target, kernel, reason (core attention lines and
//                               the mission workspace's context command that followed)
//   /core/model_state           cera.ModelState                      (core lines' "state")
//   /workspace/<name>/winners   cera.Winners: ids, types, activations (win lines)
//   /map                        foxglove.Grid, frame "odom", uint8 cells 0 free, 100 occupied,
//                               255 unknown                          (episode map lines)
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>

namespace experiments {

// Writes `out` (under its temporary name, renamed when complete) from the trace in `episode_dir`.
// Returns the message count per topic. Throws tracing::TraceError for a bad or missing trace,
// std::runtime_error if `out` cannot be written.
std::map<std::string, std::uint64_t> export_mcap(const std::filesystem::path& episode_dir,
                                                 const std::filesystem::path& out);

}  // namespace experiments

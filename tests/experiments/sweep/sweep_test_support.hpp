#pragma once
// Helpers of the sweep tests: sweep files in a test's folder, and episode folders written by
// hand (metrics.json, coverage.csv) so that summaries can be tested without running episodes.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "../experiments_test_support.hpp"
#include "experiments/sweep.hpp"

namespace experiments::testing {

// A short office scenario (no video, no trace) in `dir`.
inline std::filesystem::path short_scenario(const std::filesystem::path& dir, double duration_s = 5.0) {
  const std::filesystem::path file = dir / "short.xml";
  write_file(file, "<scenario name=\"short\">\n  <world mjcf=\"" + world_file("office").string() +
                       "\"/>\n  <run duration_s=\"" + std::to_string(duration_s) +
                       "\"/>\n  <video enabled=\"false\"/>\n  <trace level=\"none\"/>\n</scenario>\n");
  return file;
}

// A sweep file `body` (the elements inside <sweep>) as dir/sweep_file.xml.
inline std::filesystem::path sweep_file(const std::filesystem::path& dir, const std::string& body) {
  const std::filesystem::path file = dir / "sweep_file.xml";
  write_file(file, "<sweep name=\"test\">\n" + body + "</sweep>\n");
  return file;
}

inline std::string sweep_error(const std::filesystem::path& file) {
  return scenario_error([&] { load_sweep(file); });
}

}  // namespace experiments::testing

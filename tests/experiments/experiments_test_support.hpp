#pragma once
// Helpers shared by the experiments tests: the repository's folders, a fresh folder per test,
// file reading, and inline scenarios.
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <unistd.h>

#include "experiments/scenario.hpp"

namespace experiments::testing {

inline std::filesystem::path source_dir() { return CERA_SOURCE_DIR; }
inline std::filesystem::path world_file(const std::string& name) {
  return source_dir() / "models/mjcf/worlds" / (name + ".xml");
}

class TempDir {
 public:
  // Named after the running test.
  TempDir() : TempDir(current_test_name()) {}
  explicit TempDir(const std::string& name) {
    path_ = std::filesystem::temp_directory_path() / ("cera_experiments_" + name + "_" + std::to_string(::getpid()));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() { std::filesystem::remove_all(path_); }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  static std::string current_test_name() {
    const ::testing::TestInfo* test = ::testing::UnitTest::GetInstance()->current_test_info();
    return std::string(test->test_suite_name()) + "_" + test->name();
  }
  std::filesystem::path path_;
};

inline std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

inline void write_file(const std::filesystem::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

// The message of the ScenarioError that `f` throws ("" if it throws none).
template <class F>
std::string scenario_error(F&& f) {
  try {
    f();
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}

// A scenario text parsed as "test.xml" in the repository's scenarios folder.
inline Scenario parse(const std::string& xml) {
  return parse_scenario(xml, "test.xml", source_dir() / "scenarios");
}

}  // namespace experiments::testing

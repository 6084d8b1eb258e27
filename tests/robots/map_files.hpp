#pragma once
// Small floor plans written to a temporary folder for the map tests: a YAML and a PGM/PPM.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace robots::testing {

class MapFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    folder_ = std::filesystem::temp_directory_path() /
              ("robots_maps_" + std::to_string(::getpid()) + "_" + info->name());
    std::filesystem::remove_all(folder_);
    std::filesystem::create_directories(folder_);
  }
  void TearDown() override { std::filesystem::remove_all(folder_); }

  std::filesystem::path file(const std::string& name) const { return folder_ / name; }

  std::filesystem::path write(const std::string& name, const std::string& text) const {
    std::ofstream(file(name), std::ios::binary) << text;
    return file(name);
  }

  // A greyscale PGM from rows of characters: '#' black (wall), '.' white (free), '?' grey.
  std::filesystem::path write_pgm(const std::string& name, const std::vector<std::string>& rows) const {
    std::string data = "P5\n" + std::to_string(rows[0].size()) + " " + std::to_string(rows.size()) + "\n255\n";
    for (const auto& row : rows) {
      for (char c : row) data += static_cast<char>(c == '#' ? 0 : c == '?' ? 128 : 255);
    }
    return write(name, data);
  }

  // A map YAML around `image` with the project's usual thresholds; `extra` adds lines.
  std::filesystem::path write_yaml(const std::string& name, const std::string& image,
                                   const std::string& extra = "", double resolution = 0.1,
                                   const std::string& origin = "[0.0, 0.0, 0.0]") const {
    return write(name, "image: " + image + "\nresolution: " + std::to_string(resolution) + "\norigin: " + origin +
                           "\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n" + extra);
  }

 private:
  std::filesystem::path folder_;
};

}  // namespace robots::testing

// The video module in a process that records: a Recorder has it loaded (and with it OSMesa and
// videoio, which render_image_tests' LoadedLibraries test must not find), from the path this
// build made or the one CERA_RENDER_VIDEO_MODULE names, once per path.
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "process_maps.hpp"
#include "render/recorder.hpp"
#include "scoped_environment.hpp"
#include "temp_dir.hpp"
#include "test_world.hpp"

namespace render {
namespace {

using testing::load_test_world;
using testing::robot_at;
using testing::small_frames;

const std::string kModuleName = std::filesystem::path(CERA_RENDER_VIDEO_MODULE_FILE).filename().string();

TEST(VideoModuleLoaded, ARecorderHasTheModuleAndTheVideoLibrariesLoaded) {
  const auto model = load_test_world();
  Recorder recorder(*model, small_frames());
  EXPECT_EQ(test_support::mapped_libraries({kModuleName}), std::vector<std::string>{CERA_RENDER_VIDEO_MODULE_FILE});
  for (const char* library : {"libOSMesa.so", "libopencv_videoio.so"}) {
    EXPECT_EQ(test_support::mapped_libraries({library}).size(), 1u) << library;
  }
  EXPECT_TRUE(recorder.submit(robot_at(*model, 0.0, 0.0, 0.0, 0.0)));
  EXPECT_EQ(recorder.close().rendered, 1);
}

TEST(VideoModuleLoaded, TheEnvironmentChoosesTheModule) {
  const auto model = load_test_world();
  testing::TempDir dir;
  const std::filesystem::path link = dir / "elsewhere.so";
  std::filesystem::create_symlink(CERA_RENDER_VIDEO_MODULE_FILE, link);
  testing::ScopedEnvironment module("CERA_RENDER_VIDEO_MODULE", link.c_str());
  Recorder recorder(*model, small_frames());
  EXPECT_TRUE(recorder.submit(robot_at(*model, 0.0, 0.0, 0.0, 0.0)));
  EXPECT_EQ(recorder.close().rendered, 1);
  // loaded once per process and path: the next Recorder does not open the file again
  std::filesystem::remove(link);
  Recorder again(*model, small_frames());
  EXPECT_EQ(again.close().rendered, 0);
}

}  // namespace
}  // namespace render

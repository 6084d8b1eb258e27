// Recorder without its video module (render_image_tests: a process that never renders). The
// module is loaded by the first Recorder; one that cannot be loaded, or lacks the factory, is a
// one-line RenderError naming the path; options and model names are checked before loading.
#include <dlfcn.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "expect_error.hpp"
#include "process_maps.hpp"
#include "render/recorder.hpp"
#include "scoped_environment.hpp"
#include "temp_dir.hpp"
#include "test_world.hpp"

namespace render {
namespace {

using testing::expect_error;
using testing::load_test_world;
using testing::ScopedEnvironment;
using testing::small_frames;
using testing::start_failure;
using testing::TempDir;

constexpr const char* kModuleVariable = "CERA_RENDER_VIDEO_MODULE";

TEST(VideoModule, AMissingModuleIsAOneLineRenderErrorNamingThePath) {
  const auto model = load_test_world();
  TempDir dir;
  const std::string path = (dir / "no-such-module.so").string();
  ScopedEnvironment module(kModuleVariable, path.c_str());
  RecorderOptions options = small_frames();
  options.video_path = dir / "video.mp4";
  const std::string message = start_failure(*model, options);
  EXPECT_EQ(message.rfind("render: cannot load the video module '" + path + "': ", 0), 0u) << message;
  EXPECT_NE(message.find("No such file or directory"), std::string::npos) << message;  // dlerror()
  EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  EXPECT_TRUE(std::filesystem::is_empty(dir.path()));  // no video, finished or partial
  // and it is the same the second time: a failed load is tried again, not cached as loaded
  EXPECT_EQ(start_failure(*model, options), message);
  EXPECT_EQ(test_support::mapped_libraries(test_support::video_library_prefixes()), std::vector<std::string>{});
}

TEST(VideoModule, AFileThatIsNotALibraryIsARenderError) {
  const auto model = load_test_world();
  TempDir dir;
  const std::string path = (dir / "libfake.so").string();
  std::ofstream(path) << "not a shared library\n";
  ScopedEnvironment module(kModuleVariable, path.c_str());
  const std::string message = start_failure(*model, small_frames());
  EXPECT_EQ(message.rfind("render: cannot load the video module '" + path + "': ", 0), 0u) << message;
  EXPECT_EQ(message.find('\n'), std::string::npos) << message;
}

TEST(VideoModule, ALibraryWithoutTheFactoryIsARenderError) {
  const auto model = load_test_world();
  Dl_info mujoco{};  // a real shared library, already loaded, that is not the video module
  ASSERT_NE(::dladdr(reinterpret_cast<void*>(&mj_version), &mujoco), 0);
  ScopedEnvironment module(kModuleVariable, mujoco.dli_fname);
  const std::string message = start_failure(*model, small_frames());
  EXPECT_EQ(message.rfind(std::string("render: the video module '") + mujoco.dli_fname +
                              "' has no cera_render_video_recorder_v1: ",
                          0),
            0u)
      << message;
  EXPECT_EQ(message.find('\n'), std::string::npos) << message;
}

TEST(VideoModule, OptionsAndModelNamesAreCheckedBeforeTheModuleIsLoaded) {
  const auto model = load_test_world();
  ScopedEnvironment module(kModuleVariable, "/nonexistent-folder/libcera_render_video.so");
  expect_error([&] { Recorder recorder(*model, small_frames(161, 120)); }, "width and height must be even");
  RecorderOptions nobody = small_frames();
  nobody.robot_body = "nobody";
  expect_error([&] { Recorder recorder(*model, nobody); }, "no body named 'nobody'");
  RecorderOptions no_site = small_frames();
  no_site.bumper_sites.push_back("bumper_nowhere");
  expect_error([&] { Recorder recorder(*model, no_site); }, "no bumper site named 'bumper_nowhere'");
  // good options reach the loader
  EXPECT_NE(start_failure(*model, small_frames()).find("/nonexistent-folder/libcera_render_video.so"),
            std::string::npos);
}

}  // namespace
}  // namespace render

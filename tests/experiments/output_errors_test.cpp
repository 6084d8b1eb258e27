// Outputs that cannot be written, as users meet them (a full disk, a file-size limit): no file
// reaches its final name unless it was written whole, no temporary file is left behind, and the
// status is io_error in metrics.json where there is room for it and on stderr in any case. Before
// the fix a 1 MB tmpfs as --out got a truncated trace and a video.mp4 without its moov box
// under their final names, an error naming another file, .tmp files, and exit 3 with no status.
#include <sys/mount.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include "experiments_test_support.hpp"

namespace experiments {
namespace {

using Process = testing::CeraProcess;

std::filesystem::path io_scenario(const std::filesystem::path& dir, const std::string& extra) {
  const std::filesystem::path file = dir / "io.xml";
  testing::write_file(file, "<scenario name=\"io\">\n  <world mjcf=\"" + testing::world_file("office").string() +
                                "\"/>\n  <run duration_s=\"20\"/>\n  <video width=\"320\" height=\"240\" fps=\"10\"/>\n" + extra +
                                "</scenario>\n");
  return file;
}

// `cera run` under a file-size limit (RLIMIT_FSIZE, as `ulimit -f` or a batch system sets it).
Process run_limited(std::uintmax_t max_file_bytes, const std::vector<std::string>& args, const std::filesystem::path& dir) {
  std::vector<std::string> all{"--fsize=" + std::to_string(max_file_bytes), CERA_BINARY};
  all.insert(all.end(), args.begin(), args.end());
  return testing::start_program("/usr/bin/prlimit", all, dir / "cera.out", dir / "cera.err");
}

void expect_no_partial_file(const std::filesystem::path& dir) {
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    EXPECT_EQ(name.find(".tmp"), std::string::npos) << name;
    EXPECT_EQ(name.find("partial"), std::string::npos) << name;
  }
}

TEST(OutputErrors, ATracePastTheFileSizeLimitEndsTheEpisodeAsIoError) {
  if (!std::filesystem::exists("/usr/bin/prlimit")) GTEST_SKIP() << "SKIPPED: no /usr/bin/prlimit (util-linux)";
  testing::TempDir dir;
  const std::filesystem::path ep = dir / "ep";
  const Process p = run_limited(200000, {"run", io_scenario(dir.path(), "").string(), "--no-video", "--out", ep.string()}, dir.path());
  EXPECT_EQ(p.wait(), 3) << testing::read_file(p.err);
  const nlohmann::json m = nlohmann::json::parse(testing::read_file(ep / "metrics.json"));
  EXPECT_EQ(m["status"], "io_error");
  const std::string message = m["message"];
  EXPECT_EQ(message.rfind((ep / "trace.jsonl.zst").string() + ": cannot write the trace (File too large) (the episode stopped at t = ", 0), 0u)
      << message;
  EXPECT_LT(m["sim_time_s"].get<double>(), 20.0);  // it stopped: nothing more could be kept
  EXPECT_EQ(testing::read_file(p.err), "cera: io_error: " + message + "\n");
  EXPECT_FALSE(std::filesystem::exists(ep / "trace.jsonl.zst"));
  EXPECT_FALSE(std::filesystem::exists(ep / "trace.index.json"));
  for (const char* kept : {"coverage.csv", "map.png", "coverage.png", "scenario.xml"}) EXPECT_TRUE(std::filesystem::exists(ep / kept)) << kept;
  expect_no_partial_file(ep);
}

// A video the writer could not finish (here the file-size limit) is never named video.mp4: the
// writer's own error, or the check of the file's MP4 boxes before it is renamed, drops it as a
// renderer failure is; the episode's data is complete.
TEST(OutputErrors, AVideoCutShortIsNeverNamedVideoMp4) {
  if (!std::filesystem::exists("/usr/bin/prlimit")) GTEST_SKIP() << "SKIPPED: no /usr/bin/prlimit (util-linux)";
  testing::TempDir dir;
  const std::filesystem::path ep = dir / "ep";
  const Process p = run_limited(50000, {"run", io_scenario(dir.path(), "  <trace level=\"none\"/>\n").string(), "--duration", "3",
                                        "--out", ep.string()},
                                dir.path());
  EXPECT_EQ(p.wait(), 0) << testing::read_file(p.err);
  const nlohmann::json m = nlohmann::json::parse(testing::read_file(ep / "metrics.json"));
  EXPECT_EQ(m["status"], "completed");
  EXPECT_FALSE(m["video"]["written"].get<bool>());
  const std::string video_error = m["video_error"].is_string() ? m["video_error"].get<std::string>() : "";
  EXPECT_TRUE(video_error.find("is incomplete") != std::string::npos ||
              video_error.find("File too large") != std::string::npos)
      << video_error;
  EXPECT_FALSE(std::filesystem::exists(ep / "video.mp4"));
  expect_no_partial_file(ep);
}

// The case: a 1 MB tmpfs as --out. Whatever fits is complete; what does not is missing;
// the status is on stderr, and in metrics.json if that fit.
TEST(OutputErrors, AFullDiskLeavesOnlyCompleteFilesAndSaysSo) {
  testing::TempDir dir;
  const std::filesystem::path disk = dir / "disk";
  std::filesystem::create_directories(disk);
  if (::mount("tmpfs", disk.c_str(), "tmpfs", 0, "size=1m") != 0) {
    GTEST_SKIP() << "SKIPPED: cannot mount a 1 MB tmpfs here (" << std::strerror(errno)
                 << "); the file-size limit tests above cover the same paths";
  }
  const std::filesystem::path ep = disk / "ep";
  const Process p = testing::start_cera({"run", io_scenario(dir.path(), "").string(), "--out", ep.string()}, dir / "cera.out",
                                        dir / "cera.err");
  const int code = p.wait();
  const std::string err = testing::read_file(p.err);
  EXPECT_EQ(code, 3) << err;
  EXPECT_EQ(err.rfind("cera: io_error: ", 0), 0u) << err;
  EXPECT_EQ(err.find("\ncera: io_error"), std::string::npos) << err;  // said once (a dropped video may add a line of its own)
  if (std::filesystem::exists(ep / "metrics.json")) {
    EXPECT_EQ(nlohmann::json::parse(testing::read_file(ep / "metrics.json"))["status"], "io_error");
  }
  EXPECT_FALSE(std::filesystem::exists(ep / "trace.jsonl.zst"));  // it is what filled the disk
  EXPECT_FALSE(std::filesystem::exists(ep / "trace.index.json"));
  // its temporary file removed, the rest may fit again: a video there must be whole
  if (std::filesystem::exists(ep / "video.mp4") && std::filesystem::exists("/usr/bin/ffprobe")) {
    const std::string probe = "/usr/bin/ffprobe -v error -show_entries format=duration -of csv=p=0 " + (ep / "video.mp4").string();
    EXPECT_EQ(std::system((probe + " > /dev/null 2>&1").c_str()), 0) << "an incomplete video.mp4";
  }
  expect_no_partial_file(ep);
  ::umount2(disk.c_str(), MNT_DETACH);
}

}  // namespace
}  // namespace experiments

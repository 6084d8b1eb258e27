#include "episode_folder.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <system_error>

#include "experiments/output_files.hpp"
#include "experiments/scenario.hpp"

namespace experiments::detail {

namespace {

constexpr const char kMarkerText[] =
    "This folder holds an episode written by cera (CERA-CRANIUM test bed); cera run may write into it again.\n";
// The first line of every resolved scenario.xml (scenario_writer.cpp): how an episode folder from
// before the marker is told from a user's folder holding a scenario.xml of their own.
constexpr std::string_view kResolvedScenarioStart =
    "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<!-- Resolved scenario: every setting, defaults included";


// The system's refusals that the person giving the path can fix are bad input (exit 2); a full
// disk or an I/O error is not (runtime_error, exit 3).
[[noreturn]] void fail(const std::filesystem::path& dir, const std::string& what, int error) {
  const std::string message = dir.string() + ": " + what + ": " + std::strerror(error);
  if (error == ENOSPC || error == EDQUOT || error == EIO) throw OutputError(message);
  throw ScenarioError(message + " (--out)");
}

bool starts_with_resolved_scenario(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::string head(kResolvedScenarioStart.size(), '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  return in && head == kResolvedScenarioStart;
}

// What in `dir` cera did not write, for the refusal; empty when cera may write there.
std::vector<std::string> foreign_entries(const std::filesystem::path& dir) {
  std::vector<std::string> names;
  std::error_code error;
  for (std::filesystem::directory_iterator it(dir, error), end; !error && it != end; it.increment(error)) {
    names.push_back(it->path().filename().string());
  }
  if (error) fail(dir, "cannot list the folder", error.value());
  if (std::find(names.begin(), names.end(), kEpisodeMarker) != names.end()) return {};
  if (names.empty()) return {};
  // an episode folder of an earlier version: only episode files, its scenario.xml cera's own;
  // anything else, and the whole folder is someone else's
  const std::vector<std::string>& ours = episode_file_names();
  const bool only_ours = std::all_of(names.begin(), names.end(), [&](const std::string& n) {
    return std::find(ours.begin(), ours.end(), n) != ours.end();
  });
  const bool scenario = std::find(names.begin(), names.end(), "scenario.xml") != names.end();
  if (only_ours && scenario && starts_with_resolved_scenario(dir / "scenario.xml")) return {};
  std::sort(names.begin(), names.end());
  return names;
}

std::string listed(const std::vector<std::string>& names) {
  std::string out;
  const std::size_t shown = std::min<std::size_t>(names.size(), 3);
  for (std::size_t i = 0; i < shown; ++i) out += (i ? ", '" : "'") + names[i] + "'";
  if (names.size() > shown) out += " and " + std::to_string(names.size() - shown) + " more";
  return out;
}

// Creates `dir` (and its parents) if missing; refuses a path that is not a folder.
void make_folder(const std::filesystem::path& dir) {
  std::error_code error;
  const std::filesystem::file_status status = std::filesystem::status(dir, error);
  if (error && error != std::errc::no_such_file_or_directory) fail(dir, "cannot use the path", error.value());
  if (std::filesystem::exists(status)) {
    if (!std::filesystem::is_directory(status)) {
      throw ScenarioError(dir.string() + ": not a folder (--out expects a folder for the episode's files)");
    }
    return;
  }
  std::filesystem::create_directories(dir, error);
  if (error) fail(dir, "cannot create the folder", error.value());
}

// Opens (creating it) the marker of `dir`, after checking that cera may write there unless the
// caller owns the folder already (a sweep's episode folder).
int open_marker(const std::filesystem::path& dir, bool owned) {
  make_folder(dir);
  const std::vector<std::string> foreign = owned ? std::vector<std::string>{} : foreign_entries(dir);
  if (!foreign.empty()) {
    throw ScenarioError(dir.string() + ": the folder holds files that cera did not write (" + listed(foreign) +
                        "); expected a new or empty folder, or an episode folder of cera's (--out)");
  }
  const std::filesystem::path marker = dir / kEpisodeMarker;
  const int fd = ::open(marker.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) fail(dir, "cannot write in the folder", errno);
  return fd;
}

void write_marker(int fd, const std::filesystem::path& dir) {
  struct stat st{};
  if (fstat(fd, &st) == 0 && st.st_size > 0) return;
  const ssize_t n = ::write(fd, kMarkerText, sizeof kMarkerText - 1);
  if (n != static_cast<ssize_t>(sizeof kMarkerText - 1)) {
    const int error = n < 0 ? errno : ENOSPC;
    ::close(fd);
    fail(dir, "cannot write the folder's marker " + std::string(kEpisodeMarker), error);
  }
}

}  // namespace

const std::vector<std::string>& episode_outputs() {
  static const std::vector<std::string> names = {"metrics.json", "scenario.xml", "trace.jsonl", "trace.jsonl.zst",
                                                 "trace.index.json", "coverage.csv", "map.png", "map_error.png",
                                                 "coverage.png", "video.mp4", "report.html", "building.yaml",
                                                 "building.png"};
  return names;
}

const std::vector<std::string>& episode_file_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out{kEpisodeMarker, "cera.log", "exit.json", "exit.tmp.json"};
    for (const std::string& name : episode_outputs()) {
      out.push_back(name);
      out.push_back(temporary_path(name).string());
    }
    out.push_back("video.mp4.partial.mp4");
    return out;
  }();
  return names;
}

EpisodeFolder EpisodeFolder::claim(const std::filesystem::path& dir) {
  const int fd = open_marker(dir, false);
  if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
    const int error = errno;
    ::close(fd);
    if (error == EWOULDBLOCK) {
      throw ScenarioError(dir.string() + ": another cera run is writing into this folder (choose another --out, "
                                         "or wait for it to end)");
    }
    fail(dir, "cannot lock the folder", error);
  }
  write_marker(fd, dir);
  return EpisodeFolder(fd);
}

EpisodeFolder::EpisodeFolder(EpisodeFolder&& other) noexcept : fd_(other.fd_) { other.fd_ = -1; }

EpisodeFolder::~EpisodeFolder() {
  if (fd_ >= 0) ::close(fd_);  // releases the lock
}

void mark_episode_folder(const std::filesystem::path& dir) {
  const int fd = open_marker(dir, true);
  write_marker(fd, dir);
  ::close(fd);
}

bool episode_folder_busy(const std::filesystem::path& dir) {
  const int fd = ::open((dir / kEpisodeMarker).c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;
  const bool busy = flock(fd, LOCK_SH | LOCK_NB) != 0 && errno == EWOULDBLOCK;
  ::close(fd);
  return busy;
}

void check_sweep_folder(const std::filesystem::path& dir) {
  make_folder(dir);
  std::error_code error;
  bool empty = true, sweep = false;
  for (std::filesystem::directory_iterator it(dir, error), end; !error && it != end; it.increment(error)) {
    const std::string name = it->path().filename().string();
    sweep = sweep || name == "sweep.xml";
    // a shard starting beside this one may be writing its sweep.xml (sweep.<pid>.tmp.xml)
    empty = empty && name.starts_with("sweep.") && name.ends_with(".tmp.xml");
  }
  if (error) fail(dir, "cannot list the folder", error.value());
  if (!empty && !sweep) {
    throw ScenarioError(dir.string() + ": the folder holds files but no sweep.xml: expected a new or empty folder, "
                                       "or the folder of this sweep (--out)");
  }
}

}  // namespace experiments::detail

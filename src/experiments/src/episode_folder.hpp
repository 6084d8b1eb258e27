#pragma once
// The folders cera writes into, and who may write there. An episode folder carries a marker file
// (kEpisodeMarker) from the moment cera takes it; `cera run --out DIR` writes only into a new or
// empty folder, a marked one, or one holding nothing but an earlier episode's files (written
// before the marker existed). Anything else (a user's scenario.xml and map, `/`) is refused, so
// that no file cera did not write is ever replaced. One run at a time holds an episode folder:
// an exclusive lock (flock) on its marker, released when the process ends however it ends.
#include <filesystem>
#include <string>
#include <vector>

namespace experiments::detail {

inline constexpr const char* kEpisodeMarker = ".cera-episode";

// The episode's output files, metrics.json first (the order they are cleared in).
const std::vector<std::string>& episode_outputs();

// The files an episode folder may hold: the episode's outputs (their temporary names too) and
// what a sweep adds beside them (cera.log, exit.json).
const std::vector<std::string>& episode_file_names();

// An episode folder held by this process until the object goes.
class EpisodeFolder {
 public:
  // Creates `dir` if missing, refuses it if it holds files cera did not write or if another
  // process holds it, marks and locks it. Throws ScenarioError (bad input: a path that is a file,
  // a folder that cannot be created or written, a foreign or busy folder) or std::runtime_error
  // (the disk is full, an I/O error). Touches nothing in the folder but the marker.
  static EpisodeFolder claim(const std::filesystem::path& dir);

  EpisodeFolder(EpisodeFolder&& other) noexcept;
  EpisodeFolder& operator=(EpisodeFolder&&) = delete;
  EpisodeFolder(const EpisodeFolder&) = delete;
  ~EpisodeFolder();

 private:
  explicit EpisodeFolder(int fd) : fd_(fd) {}
  int fd_ = -1;
};

// Creates `dir` (if missing) with its marker, for a `cera run` that will claim it: the sweep's
// episode folders (the sweep owns them: their names are its grid's), which it gives a cera.log
// first. Throws like claim(), but neither checks what the folder holds nor locks it.
void mark_episode_folder(const std::filesystem::path& dir);

// True when another process holds `dir` (an episode folder) right now.
bool episode_folder_busy(const std::filesystem::path& dir);

// A sweep folder: new, empty, or holding a sweep.xml (whose content the sweep then compares).
// Creates it if missing. Throws ScenarioError otherwise.
void check_sweep_folder(const std::filesystem::path& dir);

}  // namespace experiments::detail

#pragma once
// Episode outputs appear complete or not at all: each is written under a temporary name in
// the same folder ("metrics.tmp.json" for "metrics.json": the extension stays last, so image
// writers that choose the format by extension still work) and renamed when complete. Every
// write and the close are checked: a file that could not be written whole (a full disk, a
// file-size limit) never reaches its final name, and its temporary file is removed.
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>

namespace experiments {

// An output that could not be written: "PATH: cannot write the file: REASON". Episodes end
// as io_error when one of theirs fails.
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

std::filesystem::path temporary_path(const std::filesystem::path& final_path);

// Writes `content` to the temporary name, then renames it to `path`. Throws OutputError naming
// `path` if it cannot be written (the temporary file is removed).
void write_file_atomically(const std::filesystem::path& path, std::string_view content);

// Renames a finished temporary file to its final name (temporary_path(path) -> path). Throws
// OutputError if it cannot (the temporary file is removed).
void commit_file(const std::filesystem::path& path);

// Removes the temporary file of `path`, if any (an output given up).
void discard_file(const std::filesystem::path& path) noexcept;

}  // namespace experiments

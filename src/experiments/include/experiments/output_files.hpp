#pragma once
// Episode outputs appear complete or not at all: each is written under a temporary name in
// the same folder ("metrics.tmp.json" for "metrics.json": the extension stays last, so image
// writers that choose the format by extension still work) and renamed when complete.
#include <filesystem>
#include <string_view>

namespace experiments {

std::filesystem::path temporary_path(const std::filesystem::path& final_path);

// Writes `content` to the temporary name, then renames it to `path`. Throws
// std::runtime_error naming the file if it cannot be written.
void write_file_atomically(const std::filesystem::path& path, std::string_view content);

// Renames a finished temporary file to its final name (temporary_path(path) -> path).
void commit_file(const std::filesystem::path& path);

}  // namespace experiments

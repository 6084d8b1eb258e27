#pragma once
// Reading the files a user hands in (scenarios, sweeps, a floor plan's YAML and image): each must
// be a regular file of bounded size. A device (/dev/zero), a FIFO or a socket would never end or
// block the reader, and a huge file would be read whole before any check: both are refused
// before reading, in a message that says which.
#include <cstdint>
#include <filesystem>
#include <string>

namespace robots {

// Text inputs (a scenario, a sweep, a map's YAML) are at most this long.
inline constexpr std::uintmax_t kMaxTextInputBytes = std::uintmax_t{1} << 20;
// An MJCF world (MuJoCo reads it whole; the included robot is a few kB).
inline constexpr std::uintmax_t kMaxMjcfBytes = std::uintmax_t{64} << 20;

// The whole content of `path`. Throws std::invalid_argument without the path in the message:
// "no such file", "is a folder, not a file", "is a device, not a file", "is a FIFO, not a
// file", "is N bytes, more than the M allowed", "cannot read it: REASON".
std::string read_input_file(const std::filesystem::path& path, std::uintmax_t max_bytes);

// The same checks without reading, for a file another library opens itself (an image).
void check_input_file(const std::filesystem::path& path, std::uintmax_t max_bytes);

}  // namespace robots

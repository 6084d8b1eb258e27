#pragma once
// Which shared libraries this process has mapped, from /proc/self/maps.
#include <string>
#include <vector>

namespace test_support {

// The distinct mapped files whose name (the part after the last '/') starts with one of
// `prefixes`, e.g. {"libOSMesa.so"}. Throws std::runtime_error if /proc/self/maps cannot be read.
std::vector<std::string> mapped_libraries(const std::vector<std::string>& prefixes);

// What a process that never records a video must not have mapped: OSMesa, OpenCV's imgcodecs
// and videoio, FFmpeg's codecs.
const std::vector<std::string>& video_library_prefixes();

}  // namespace test_support

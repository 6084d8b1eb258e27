#pragma once
// Whether an MP4 file was written to its end. OpenCV's VideoWriter reports no write error: on a
// full disk it leaves a file cut short, or one without its moov box (written last, at release),
// which no player opens. The top-level boxes must tile the file exactly and include ftyp, mdat
// and moov.
#include <filesystem>
#include <optional>
#include <string>

namespace render::detail {

// Nothing when the file is a complete MP4; else what is wrong ("no moov box", ...).
std::optional<std::string> mp4_problem(const std::filesystem::path& file);

}  // namespace render::detail

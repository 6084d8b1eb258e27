#pragma once
// 8-bit greyscale PNG bytes (zlib at its highest level: the same pixels give the same bytes).
#include <cstdint>
#include <string>
#include <vector>

namespace robots::detail {

// `levels`: width * height grey levels, row-major, the top row first.
std::string grey_png(int width, int height, const std::vector<std::uint8_t>& levels);

}  // namespace robots::detail

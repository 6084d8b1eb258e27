#pragma once
// Reading PNG files back in tests, through libpng's simplified API.
#include <filesystem>

#include <opencv2/core.hpp>

namespace test_support {

// The channels the file stores: 1 grey, 2 grey + alpha, 3 colour, 4 colour + alpha.
int png_channels(const std::filesystem::path& path);

// The file's pixels, 8 bits per channel, as grey (channels 1), BGR (3: what cv::imread gives)
// or BGRA (4), converted by libpng from what the file stores. Throws std::runtime_error naming
// the file when it cannot be read.
cv::Mat read_png(const std::filesystem::path& path, int channels = 3);

}  // namespace test_support

// A PNG is the signature and chunks (length, type, data, CRC-32 of type and data); IDAT holds
// the zlib stream of the rows, each led by its filter type (0: none).
#include "png_file.hpp"

#include <stdexcept>

#include <zlib.h>

namespace robots::detail {
namespace {

void put_u32(std::string& out, std::uint32_t v) {
  for (int shift = 24; shift >= 0; shift -= 8) out += static_cast<char>((v >> shift) & 0xff);
}

void put_chunk(std::string& out, const char type[4], const std::string& data) {
  put_u32(out, static_cast<std::uint32_t>(data.size()));
  const std::string body = std::string(type, 4) + data;
  out += body;
  put_u32(out, static_cast<std::uint32_t>(
                   crc32(0L, reinterpret_cast<const Bytef*>(body.data()), static_cast<uInt>(body.size()))));
}

}  // namespace

std::string grey_png(int width, int height, const std::vector<std::uint8_t>& levels) {
  if (width <= 0 || height <= 0 || levels.size() != static_cast<std::size_t>(width) * height) {
    throw std::invalid_argument("grey_png: the levels do not match the size");
  }
  std::string raw;
  raw.reserve(static_cast<std::size_t>(width + 1) * height);
  for (int row = 0; row < height; ++row) {
    raw += '\0';
    raw.append(reinterpret_cast<const char*>(levels.data()) + static_cast<std::size_t>(row) * width, width);
  }
  uLongf size = compressBound(static_cast<uLong>(raw.size()));
  std::string packed(size, '\0');
  if (compress2(reinterpret_cast<Bytef*>(packed.data()), &size, reinterpret_cast<const Bytef*>(raw.data()),
                static_cast<uLong>(raw.size()), Z_BEST_COMPRESSION) != Z_OK) {
    throw std::runtime_error("grey_png: zlib could not compress the image");
  }
  packed.resize(size);

  std::string header;
  put_u32(header, static_cast<std::uint32_t>(width));
  put_u32(header, static_cast<std::uint32_t>(height));
  header += std::string("\x08\x00\x00\x00\x00", 5);  // 8 bits, grey, deflate, filter set 0, no interlace
  std::string png("\x89PNG\r\n\x1a\n", 8);
  put_chunk(png, "IHDR", header);
  put_chunk(png, "IDAT", packed);
  put_chunk(png, "IEND", "");
  return png;
}

}  // namespace robots::detail

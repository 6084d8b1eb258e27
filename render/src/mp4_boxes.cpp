#include "mp4_boxes.hpp"

#include <array>
#include <cstdint>
#include <fstream>
#include <system_error>

namespace render::detail {

std::optional<std::string> mp4_problem(const std::filesystem::path& file) {
  std::error_code error;
  const std::uintmax_t size = std::filesystem::file_size(file, error);
  if (error) return "cannot read it (" + error.message() + ")";
  std::ifstream in(file, std::ios::binary);
  bool ftyp = false, mdat = false, moov = false;
  std::uintmax_t at = 0;
  while (at < size) {
    std::array<unsigned char, 16> head{};
    const std::uintmax_t left = size - at;
    if (left < 8) return "it ends inside a box header (cut short)";
    in.seekg(static_cast<std::streamoff>(at));
    if (!in.read(reinterpret_cast<char*>(head.data()), left >= 16 ? 16 : 8)) return "cannot read it";
    const auto be = [&](int from, int bytes) {
      std::uintmax_t v = 0;
      for (int i = 0; i < bytes; ++i) v = (v << 8) | head[static_cast<std::size_t>(from + i)];
      return v;
    };
    std::uintmax_t box = be(0, 4);
    const std::string type(reinterpret_cast<const char*>(head.data() + 4), 4);
    if (box == 1) {
      if (left < 16) return "it ends inside a box header (cut short)";
      box = be(8, 8);
    } else if (box == 0) {
      box = left;  // to the end of the file
    }
    if (box < 8 || box > left) return "its '" + type + "' box runs past the end of the file (cut short)";
    ftyp = ftyp || type == "ftyp";
    mdat = mdat || type == "mdat";
    moov = moov || type == "moov";
    at += box;
  }
  if (!ftyp) return "no ftyp box";
  if (!mdat) return "no mdat box (no frames)";
  if (!moov) return "no moov box (its index, written last, is missing: was the disk full?)";
  return std::nullopt;
}

}  // namespace render::detail

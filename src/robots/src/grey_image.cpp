#include "grey_image.hpp"

#include <cctype>
#include <cstring>
#include <fstream>
#include <iterator>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>

#include <mujoco/mujoco.h>

#include "mujoco_ptr.hpp"

#include "mujoco_handlers.hpp"
#include "robots/errors.hpp"
#include "robots/input_file.hpp"

namespace robots::detail {
namespace {

std::string lower_extension(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

void check_size(std::int64_t width, std::int64_t height, std::int64_t max_pixels) {
  if (width * height > max_pixels) {
    throw std::runtime_error("image too large: " + std::to_string(width) + " x " + std::to_string(height) +
                             " pixels (at most " + std::to_string(max_pixels) + ")");
  }
}

// --- Netpbm: P2/P5 grey, P3/P6 colour -----------------------------------------------------
class PnmReader {
 public:
  PnmReader(std::string bytes, std::int64_t max_pixels) : bytes_(std::move(bytes)), max_pixels_(max_pixels) {}

  GreyImage read() {
    if (bytes_.size() < 2 || bytes_[0] != 'P') throw std::runtime_error("not a PGM/PPM file");
    const char kind = bytes_[1];
    if (kind != '2' && kind != '3' && kind != '5' && kind != '6') {
      throw std::runtime_error(std::string("unsupported Netpbm kind P") + kind + " (expected P2, P3, P5 or P6)");
    }
    pos_ = 2;
    GreyImage image;
    image.width = header_number();
    image.height = header_number();
    const int maxval = header_number();
    if (image.width <= 0 || image.height <= 0 || maxval <= 0 || maxval > 65535) {
      throw std::runtime_error("bad PGM/PPM header");
    }
    const int channels = kind == '3' || kind == '6' ? 3 : 1;
    const bool ascii = kind == '2' || kind == '3';
    if (!ascii) ++pos_;  // the single whitespace before the raster
    const std::size_t count = static_cast<std::size_t>(image.width) * image.height;
    check_size(image.width, image.height, max_pixels_);
    // the raster must be there before it is allocated for: a binary sample takes 1 or 2 bytes,
    // an ASCII one at least a digit and a separator (the last one may end the file)
    const std::size_t samples = count * channels;
    const std::size_t left = pos_ <= bytes_.size() ? bytes_.size() - pos_ : 0;
    const std::size_t needed = ascii ? 2 * samples - 1 : samples * (maxval > 255 ? 2 : 1);
    if (needed > left) {
      throw std::runtime_error("truncated PGM/PPM raster: the header claims " + std::to_string(image.width) + " x " +
                               std::to_string(image.height) + " pixels, the file holds at most " +
                               (ascii ? std::to_string((left + 1) / 2 / channels) : std::to_string(left / channels / (maxval > 255 ? 2 : 1))));
    }
    image.levels.resize(count);
    for (std::size_t i = 0; i < count; ++i) {
      double sum = 0.0;
      for (int c = 0; c < channels; ++c) sum += ascii ? header_number() : binary_sample(maxval);
      image.levels[i] = 255.0 * sum / channels / maxval;
    }
    return image;
  }

 private:
  void skip_space_and_comments() {
    while (pos_ < bytes_.size()) {
      if (std::isspace(static_cast<unsigned char>(bytes_[pos_]))) {
        ++pos_;
      } else if (bytes_[pos_] == '#') {
        while (pos_ < bytes_.size() && bytes_[pos_] != '\n') ++pos_;
      } else {
        break;
      }
    }
  }

  int header_number() {
    skip_space_and_comments();
    long value = 0;
    const std::size_t start = pos_;
    while (pos_ < bytes_.size() && std::isdigit(static_cast<unsigned char>(bytes_[pos_]))) {
      value = value * 10 + (bytes_[pos_++] - '0');
      if (value > (1L << 30)) throw std::runtime_error("PGM/PPM number too large: " + bytes_.substr(start, 12) + "...");
    }
    if (pos_ == start) throw std::runtime_error("truncated or malformed PGM/PPM data");
    return static_cast<int>(value);
  }

  int binary_sample(int maxval) {
    const std::size_t width = maxval > 255 ? 2 : 1;
    if (pos_ + width > bytes_.size()) throw std::runtime_error("truncated PGM/PPM raster");
    const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(bytes_[pos_ + k]); };
    const int value = width == 2 ? (byte(0) << 8) | byte(1) : byte(0);  // 16-bit samples are big-endian
    pos_ += width;
    return value;
  }

  std::string bytes_;
  std::size_t pos_ = 0;
  std::int64_t max_pixels_;
};

// --- PNG, decoded by MuJoCo as a texture -----------------------------------------------------
std::string xml_attribute(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '&') out += "&amp;";
    else if (c == '"') out += "&quot;";
    else if (c == '<') out += "&lt;";
    else out += c;
  }
  return out;
}

// The size a PNG's header (its IHDR chunk) claims, checked before lodepng allocates for it.
void check_png_size(const std::filesystem::path& path, std::int64_t max_pixels) {
  std::ifstream in(path, std::ios::binary);
  unsigned char header[24] = {};
  if (!in.read(reinterpret_cast<char*>(header), sizeof header)) return;  // lodepng names what is wrong
  if (std::memcmp(header + 12, "IHDR", 4) != 0) return;
  const auto big_endian = [&](int at) {
    return (std::int64_t{header[at]} << 24) | (header[at + 1] << 16) | (header[at + 2] << 8) | header[at + 3];
  };
  check_size(big_endian(16), big_endian(20), max_pixels);
}

GreyImage read_png(const std::filesystem::path& path, std::int64_t max_pixels) {
  check_png_size(path, max_pixels);
  const std::string xml = "<mujoco><asset><texture name=\"image\" type=\"2d\" file=\"" +
                          xml_attribute(std::filesystem::absolute(path).string()) + "\"/></asset></mujoco>";
  VfsPtr vfs(new mjVFS);
  mj_defaultVFS(vfs.get());
  if (mj_makeEmptyFileVFS(vfs.get(), "png_reader.xml", static_cast<int>(xml.size())) != 0) {
    throw std::runtime_error("cannot make the in-memory texture model");
  }
  std::memcpy(vfs->filedata[mj_findFileVFS(vfs.get(), "png_reader.xml")], xml.data(), xml.size());

  install_mujoco_handlers();
  char message[1024] = "";
  mjModel* model = nullptr;
  {
    std::lock_guard lock(mujoco_loader_mutex());
    try {
      model = mj_loadXML("png_reader.xml", vfs.get(), message, sizeof message);
    } catch (const MujocoError& e) {
      throw std::runtime_error(e.what());
    }
    take_thread_warnings();
  }
  if (!model) throw std::runtime_error("not a readable PNG (" + one_line(message) + ")");
  GreyImage image;
  image.width = model->tex_width[0];
  image.height = model->tex_height[0];
  image.levels.resize(static_cast<std::size_t>(image.width) * image.height);
  const mjtByte* rgb = model->tex_rgb + model->tex_adr[0];
  for (std::size_t i = 0; i < image.levels.size(); ++i) {
    image.levels[i] = (rgb[3 * i] + rgb[3 * i + 1] + rgb[3 * i + 2]) / 3.0;
  }
  mj_deleteModel(model);
  return image;
}

}  // namespace

GreyImage read_grey_image(const std::filesystem::path& path, std::int64_t max_pixels, std::uintmax_t max_bytes) {
  const std::string ext = lower_extension(path);
  try {
    check_input_file(path, max_bytes);  // a FIFO or a device would never end
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(std::string("the image file ") + e.what());
  }
  if (ext == ".png") return read_png(path, max_pixels);
  if (ext == ".pgm" || ext == ".ppm" || ext == ".pnm") {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw std::runtime_error("cannot open the image");
    return PnmReader(std::string(std::istreambuf_iterator<char>(in), {}), max_pixels).read();
  }
  throw std::runtime_error("unsupported image type '" + ext + "' (expected .pgm, .ppm or .png)");
}

}  // namespace robots::detail

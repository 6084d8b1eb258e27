#include "process_maps.hpp"

#include <algorithm>
#include <fstream>
#include <stdexcept>

namespace test_support {

std::vector<std::string> mapped_libraries(const std::vector<std::string>& prefixes) {
  std::ifstream maps("/proc/self/maps");
  if (!maps) throw std::runtime_error("cannot read /proc/self/maps");
  std::vector<std::string> found;
  for (std::string line; std::getline(maps, line);) {
    const std::size_t path_start = line.find('/');  // address, perms, offset, dev, inode, then the path
    if (path_start == std::string::npos) continue;
    const std::string path = line.substr(path_start);
    const std::string name = path.substr(path.rfind('/') + 1);
    const bool wanted = std::any_of(prefixes.begin(), prefixes.end(),
                                    [&name](const std::string& prefix) { return name.rfind(prefix, 0) == 0; });
    if (wanted && std::find(found.begin(), found.end(), path) == found.end()) found.push_back(path);
  }
  return found;
}

const std::vector<std::string>& video_library_prefixes() {
  static const std::vector<std::string> prefixes = {"libOSMesa.so", "libopencv_imgcodecs.so",
                                                    "libopencv_videoio.so", "libavcodec.so"};
  return prefixes;
}

}  // namespace test_support

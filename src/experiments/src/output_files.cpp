#include "experiments/output_files.hpp"

#include <fstream>
#include <stdexcept>
#include <system_error>

namespace experiments {

std::filesystem::path temporary_path(const std::filesystem::path& final_path) {
  std::filesystem::path p = final_path;
  p.replace_filename(final_path.stem().string() + ".tmp" + final_path.extension().string());
  return p;
}

void write_file_atomically(const std::filesystem::path& path, std::string_view content) {
  const std::filesystem::path temp = temporary_path(path);
  {
    std::ofstream out(temp, std::ios::binary | std::ios::trunc);
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
    out.close();
    if (!out) {
      std::error_code ec;
      std::filesystem::remove(temp, ec);  // a torn file, even under its temporary name, is not left
      throw std::runtime_error(temp.string() + ": cannot write the file");
    }
  }
  commit_file(path);
}

void commit_file(const std::filesystem::path& path) {
  std::error_code ec;
  std::filesystem::rename(temporary_path(path), path, ec);
  if (ec) throw std::runtime_error(path.string() + ": cannot rename the finished file into place: " + ec.message());
}

}  // namespace experiments

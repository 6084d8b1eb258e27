#include "experiments/output_files.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <system_error>

namespace experiments {

namespace {

[[noreturn]] void cannot_write(const std::filesystem::path& path, int error) {
  discard_file(path);
  throw OutputError(path.string() + ": cannot write the file: " + std::strerror(error));
}

}  // namespace

std::filesystem::path temporary_path(const std::filesystem::path& final_path) {
  std::filesystem::path p = final_path;
  p.replace_filename(final_path.stem().string() + ".tmp" + final_path.extension().string());
  return p;
}

void write_file_atomically(const std::filesystem::path& path, std::string_view content) {
  const std::filesystem::path temp = temporary_path(path);
  const int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) cannot_write(path, errno);
  for (std::size_t done = 0; done < content.size();) {
    const ssize_t n = ::write(fd, content.data() + done, content.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int error = n < 0 ? errno : ENOSPC;
      ::close(fd);
      cannot_write(path, error);
    }
    done += static_cast<std::size_t>(n);
  }
  if (::close(fd) != 0) cannot_write(path, errno);  // NFS reports some write errors only here
  commit_file(path);
}

void commit_file(const std::filesystem::path& path) {
  std::error_code ec;
  std::filesystem::rename(temporary_path(path), path, ec);
  if (ec) {
    discard_file(path);
    throw OutputError(path.string() + ": cannot rename the finished file into place: " + ec.message());
  }
}

void discard_file(const std::filesystem::path& path) noexcept {
  std::error_code ignored;
  std::filesystem::remove(temporary_path(path), ignored);
}

}  // namespace experiments

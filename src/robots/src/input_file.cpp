#include "robots/input_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace robots {

namespace {

[[noreturn]] void refuse(const std::string& what) { throw std::invalid_argument(what); }

std::string size_text(std::uintmax_t bytes) { return std::to_string(bytes) + " bytes"; }

// Opens without blocking (a FIFO with no writer would block open() itself) and checks what it is.
int open_checked(const std::filesystem::path& path, std::uintmax_t max_bytes) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
  if (fd < 0) {
    const int error = errno;
    if (error == ENOENT) refuse("no such file");
    refuse(std::string("cannot read it: ") + std::strerror(error));
  }
  struct stat st{};
  if (fstat(fd, &st) != 0) {
    const int error = errno;
    ::close(fd);
    refuse(std::string("cannot read it: ") + std::strerror(error));
  }
  const char* kind = S_ISDIR(st.st_mode)                          ? "a folder"
                     : S_ISCHR(st.st_mode) || S_ISBLK(st.st_mode) ? "a device"
                     : S_ISFIFO(st.st_mode)                       ? "a FIFO"
                     : S_ISSOCK(st.st_mode)                       ? "a socket"
                     : S_ISREG(st.st_mode)                        ? nullptr
                                                                  : "not a regular file";
  if (kind) {
    ::close(fd);
    refuse(std::string("is ") + kind + ", not a file");
  }
  if (static_cast<std::uintmax_t>(st.st_size) > max_bytes) {
    ::close(fd);
    refuse("is " + size_text(static_cast<std::uintmax_t>(st.st_size)) + ", more than the " + size_text(max_bytes) +
           " allowed");
  }
  return fd;
}

}  // namespace

std::string read_input_file(const std::filesystem::path& path, std::uintmax_t max_bytes) {
  const int fd = open_checked(path, max_bytes);
  std::string text;
  char buffer[65536];
  while (true) {
    const ssize_t n = ::read(fd, buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int error = errno;
      ::close(fd);
      refuse(std::string("cannot read it: ") + std::strerror(error));
    }
    if (n == 0) break;
    text.append(buffer, static_cast<std::size_t>(n));
    // a file that grows while read, or one whose size the system does not know (/proc)
    if (text.size() > max_bytes) {
      ::close(fd);
      refuse("is more than the " + size_text(max_bytes) + " allowed");
    }
  }
  ::close(fd);
  return text;
}

void check_input_file(const std::filesystem::path& path, std::uintmax_t max_bytes) {
  ::close(open_checked(path, max_bytes));
}

}  // namespace robots

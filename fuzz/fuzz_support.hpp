#pragma once
// What every fuzz target checks: a parser given bad input throws its own error type with one
// line naming the input ("<source>:<line>: ..." or "<source>: ..."). Anything else is a
// finding: the target prints it and aborts, so that libFuzzer saves the input.
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

namespace cera_fuzz {

[[noreturn]] inline void finding(const std::string& what) {
  std::fprintf(stderr, "FINDING: %s\n", what.c_str());
  std::abort();
}

// A parser's message for bad input: one line, starting with the name of the input it read.
inline void check_error_message(std::string_view message, std::string_view source) {
  if (message.find('\n') != std::string_view::npos || message.find('\r') != std::string_view::npos) {
    finding("error message spans several lines: " + std::string(message));
  }
  if (message.substr(0, source.size()) != source) {
    finding("error message does not start with '" + std::string(source) + "': " + std::string(message));
  }
}

// A folder of this process's own, for the files a parser reads (removed at exit).
class ScratchDir {
 public:
  ScratchDir() {
    std::string pattern = (std::filesystem::temp_directory_path() / "cera_fuzz_XXXXXX").string();
    if (!mkdtemp(pattern.data())) finding("cannot make a scratch folder");
    path_ = pattern;
  }
  ~ScratchDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  const std::filesystem::path& path() const { return path_; }

  std::filesystem::path write(const std::string& name, std::string_view bytes) const {
    const std::filesystem::path file = path_ / name;
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    if (!out) finding("cannot write " + file.string());
    return file;
  }

 private:
  std::filesystem::path path_;
};

}  // namespace cera_fuzz

#pragma once
// Helpers for the tracing tests: a fresh folder per test, files, trace lines, and a whole-file
// zstd decompression that does not use the index (as `zstdcat` reads the file).
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <zstd.h>

#include "tracing/trace_file_writer.hpp"

namespace tracing::testing {

class TempDir {
 public:
  TempDir() {
    const ::testing::TestInfo* test = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = std::filesystem::temp_directory_path() /
            ("cera_tracing_" + std::string(test->test_suite_name()) + "_" + test->name() + "_" + std::to_string(::getpid()));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() { std::filesystem::remove_all(path_); }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

inline std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

inline void write_file(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
}

// Every frame of a zstd file, one after another, as a stream decoder reads them.
inline std::string zstd_decompress_file(const std::filesystem::path& path) {
  const std::string in = read_file(path);
  ZSTD_DStream* d = ZSTD_createDStream();
  std::string out;
  ZSTD_inBuffer input{in.data(), in.size(), 0};
  std::string buf(ZSTD_DStreamOutSize(), '\0');
  while (input.pos < input.size) {
    ZSTD_outBuffer output{buf.data(), buf.size(), 0};
    const std::size_t r = ZSTD_decompressStream(d, &output, &input);
    if (ZSTD_isError(r)) {
      ZSTD_freeDStream(d);
      throw std::runtime_error(ZSTD_getErrorName(r));
    }
    out.append(buf.data(), output.pos);
  }
  ZSTD_freeDStream(d);
  return out;
}

// A trace line as CRANIUM writes them.
inline std::string line(long t, const std::string& ws, const std::string& ev, const std::string& rest = "") {
  return "{\"t\":" + std::to_string(t) + ",\"ws\":\"" + ws + "\",\"ev\":\"" + ev + "\"" + rest + "}";
}

inline std::string post(long t, const std::string& ws, unsigned long long id, const std::string& type,
                        const std::string& by, const std::string& from, double activation = 0.5) {
  return line(t, ws, "post",
              ",\"id\":" + std::to_string(id) + ",\"type\":\"" + type + "\",\"by\":\"" + by +
                  "\",\"activation\":" + std::to_string(activation) + ",\"salience\":0.5,\"from\":[" + from +
                  "],\"j\":[],\"data\":{}");
}

// Writes `lines` to DIR/trace.jsonl.zst (or .jsonl) with its index, as an episode does.
inline TraceIndex write_trace(const std::filesystem::path& dir, const std::vector<std::string>& lines,
                              TraceFileOptions options = {}) {
  const std::string name(options.compression == Compression::zstd ? kCompressedTraceName : kPlainTraceName);
  TraceFileWriter w(dir / name, name, options);
  for (const std::string& l : lines) w.write_line(l);
  const TraceIndex index = w.close();
  write_file(dir / std::string(kIndexName), to_json(index));
  return index;
}

inline std::string joined(const std::vector<std::string>& lines) {
  std::string s;
  for (const std::string& l : lines) s += l + "\n";
  return s;
}

}  // namespace tracing::testing

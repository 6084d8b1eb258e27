#include "cranium/trace.hpp"

#include <cstdio>
#include <stdexcept>

namespace cranium {

namespace {
// Written out when this much is collected: large writes, little memory.
constexpr std::size_t kWriteBlock = 256 * 1024;
}  // namespace

JsonLinesFileSink::JsonLinesFileSink(const std::string& path)
    : file_(std::fopen(path.c_str(), "ab")), path_(path) {
  if (file_ == nullptr) {
    throw std::runtime_error("JsonLinesFileSink: cannot open '" + path + "' for appending");
  }
  std::setvbuf(file_, nullptr, _IONBF, 0);  // pending_ is the buffer
  pending_.reserve(kWriteBlock + 4096);
}

JsonLinesFileSink::~JsonLinesFileSink() {
  try {
    std::lock_guard lock(mutex_);
    write_out_locked();
  } catch (...) {
    // a destructor cannot report it; flush() can
  }
  std::fclose(file_);
}

void JsonLinesFileSink::write_line(std::string_view json_object) {
  std::lock_guard lock(mutex_);
  pending_.append(json_object);
  pending_ += '\n';
  if (pending_.size() >= kWriteBlock) write_out_locked();
}

void JsonLinesFileSink::flush() {
  std::lock_guard lock(mutex_);
  write_out_locked();
}

void JsonLinesFileSink::write_out_locked() {
  if (pending_.empty()) return;
  const std::size_t written = std::fwrite(pending_.data(), 1, pending_.size(), file_);
  const bool complete = written == pending_.size();
  pending_.clear();  // what failed is not retried: the error names the file
  if (!complete) throw std::runtime_error("JsonLinesFileSink: cannot write to '" + path_ + "'");
}

void MemoryTraceSink::write_line(std::string_view json_object) {
  std::lock_guard lock(mutex_);
  lines_.emplace_back(json_object);
}

std::vector<std::string> MemoryTraceSink::lines() const {
  std::lock_guard lock(mutex_);
  return lines_;
}

std::string MemoryTraceSink::joined() const {
  std::lock_guard lock(mutex_);
  std::string all;
  for (const std::string& line : lines_) {
    all += line;
    all += '\n';
  }
  return all;
}

void MemoryTraceSink::clear() {
  std::lock_guard lock(mutex_);
  lines_.clear();
}

}  // namespace cranium

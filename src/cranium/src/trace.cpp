#include "cranium/trace.hpp"

#include <stdexcept>

namespace cranium {

JsonLinesFileSink::JsonLinesFileSink(const std::string& path)
    : out_(path, std::ios::out | std::ios::app), path_(path) {
  if (!out_) throw std::runtime_error("JsonLinesFileSink: cannot open '" + path + "' for appending");
}

void JsonLinesFileSink::write_line(std::string_view json_object) {
  std::lock_guard lock(mutex_);
  out_.write(json_object.data(), static_cast<std::streamsize>(json_object.size()));
  out_.put('\n');
  if (!out_) throw std::runtime_error("JsonLinesFileSink: cannot write to '" + path_ + "'");
}

void JsonLinesFileSink::flush() {
  std::lock_guard lock(mutex_);
  out_.flush();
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

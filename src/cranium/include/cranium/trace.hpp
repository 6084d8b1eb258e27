#pragma once
// Trace sinks receive one JSON object per line: posts, activation changes, wins, context
// and parameter commands, dispatches, evictions. Layers above CRANIUM (CERA) write their own
// events to the same sink. Sinks are thread-safe.
#include <cstdint>
#include <fstream>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

namespace cranium {

// Which events a workspace writes.
enum TraceEvent : std::uint32_t {
  kTracePost = 1u << 0,
  kTraceActivation = 1u << 1,  // one line per context command: every item's new activation
  kTraceWin = 1u << 2,
  kTraceCommand = 1u << 3,     // context and parameter commands
  kTraceDispatch = 1u << 4,
  kTraceDrop = 1u << 5,        // evictions and expiries
  kTraceAll = 0xffffffffu,
};

class TraceSink {
 public:
  virtual ~TraceSink() = default;
  virtual void write_line(std::string_view json_object) = 0;  // without the newline
  virtual void flush() {}
};

// Appends lines to a file. Throws std::runtime_error naming the path if it cannot be opened.
class JsonLinesFileSink final : public TraceSink {
 public:
  explicit JsonLinesFileSink(const std::string& path);
  void write_line(std::string_view json_object) override;
  void flush() override;

 private:
  std::mutex mutex_;
  std::ofstream out_;
  std::string path_;
};

// Keeps lines in memory (tests, comparisons).
class MemoryTraceSink final : public TraceSink {
 public:
  void write_line(std::string_view json_object) override;
  std::vector<std::string> lines() const;
  std::string joined() const;  // every line followed by '\n'
  void clear();

 private:
  mutable std::mutex mutex_;
  std::vector<std::string> lines_;
};

}  // namespace cranium

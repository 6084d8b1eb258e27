#include "episode_trace.hpp"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "experiments/output_files.hpp"

namespace experiments::detail {

std::uint32_t trace_events(TraceLevel level) {
  switch (level) {
    case TraceLevel::none: return cranium::kTraceError;
    case TraceLevel::commands: return cranium::kTraceWin | cranium::kTraceCommand | cranium::kTraceError;
    case TraceLevel::standard: return cranium::kTraceAll & ~cranium::kTraceActivation;
    case TraceLevel::full: return cranium::kTraceAll;
  }
  return cranium::kTraceAll;
}

EpisodeTrace::EpisodeTrace(const std::filesystem::path& file, bool record, const std::vector<Expectation>& expectations,
                           const std::filesystem::path& shown_as)
    : shown_as_(shown_as.empty() ? file : shown_as), posts_(expectations) {
  std::ofstream empty(file, std::ios::trunc);  // the file sink appends
  if (!empty) throw OutputError(shown_as_.string() + ": cannot write the file: " + std::strerror(errno));
  empty.close();
  if (record) file_ = std::make_unique<cranium::JsonLinesFileSink>(file.string());
}

void EpisodeTrace::write_failed(int error) {
  std::lock_guard lock(mutex_);
  if (!io_error_) {
    io_error_ = shown_as_.string() + ": cannot write the file" + (error ? std::string(": ") + std::strerror(error) : "");
  }
  failed_.store(true);
}

std::optional<std::string> EpisodeTrace::io_error() const {
  std::lock_guard lock(mutex_);
  return io_error_;
}

void EpisodeTrace::write_line(std::string_view line) {
  // every line starts {"t":..,"ws":"..","ev":"..": look no further than the first few fields
  if (line.substr(0, 96).find("\"ev\":\"error\"") != std::string_view::npos) {
    std::lock_guard lock(mutex_);
    if (!error_) {
      const nlohmann::json j = nlohmann::json::parse(line, nullptr, false);
      if (j.is_object()) {
        error_ = j.value("proc", std::string("a processor")) + " in " + j.value("ws", std::string("?")) + ": " +
                 j.value("what", std::string("?"));
      } else {
        error_ = std::string(line);
      }
    }
  }
  posts_.observe(line);
  if (!file_ || failed_.load()) return;
  errno = 0;
  try {
    file_->write_line(line);
  } catch (const std::exception&) {
    write_failed(errno);  // the sink's write(2) failed just now
  }
}

void EpisodeTrace::flush() {
  if (!file_ || failed_.load()) return;
  errno = 0;
  try {
    file_->flush();
  } catch (const std::exception&) {
    write_failed(errno);
  }
}

void EpisodeTrace::close() {
  flush();
  file_.reset();
}

std::optional<std::string> EpisodeTrace::first_processor_error() const {
  std::lock_guard lock(mutex_);
  return error_;
}

}  // namespace experiments::detail

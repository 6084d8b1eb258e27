#pragma once
// The sink the agent writes its trace to: trace.jsonl (under its temporary name) unless the
// scenario's trace level is none, and a watch for processor errors. In free-running scheduling
// a processor's exception stays on its worker thread (CRANIUM counts it and traces an "error"
// line); this is where the runner learns of it and ends the episode as a model error.
#include <atomic>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "cranium/trace.hpp"
#include "episode_expectations.hpp"
#include "experiments/scenario.hpp"

namespace experiments::detail {

// The workspace events each trace level asks for (errors always, for the watch).
std::uint32_t trace_events(TraceLevel level);

class EpisodeTrace final : public cranium::TraceSink {
 public:
  // Creates `file` (empty; throws OutputError naming `shown_as` if it cannot); the lines go into
  // it when `record`. The post expectations among `expectations` watch the lines as they pass.
  EpisodeTrace(const std::filesystem::path& file, bool record, const std::vector<Expectation>& expectations = {},
               const std::filesystem::path& shown_as = {});
  // A line that cannot be written (a full disk) is an io_error(), never an exception into the
  // agent; the lines after it are not written.
  void write_line(std::string_view json_object) override;
  void flush() override;
  void close();                                  // flushes and closes the file

  // "<shown_as>: cannot write the file: REASON" once a write failed. Thread-safe.
  std::optional<std::string> io_error() const;
  bool failed() const { return failed_.load(); }  // io_error() is set; lock-free

  // "<processor> in <workspace>: <what>" of the first error line, if any. Thread-safe.
  std::optional<std::string> first_processor_error() const;
  // PostWatch::first_matches(). Thread-safe.
  std::vector<std::optional<TimeMs>> first_posts() const { return posts_.first_matches(); }

 private:
  void write_failed(int error);

  std::unique_ptr<cranium::JsonLinesFileSink> file_;
  std::filesystem::path shown_as_;
  PostWatch posts_;
  mutable std::mutex mutex_;
  std::optional<std::string> error_;
  std::optional<std::string> io_error_;          // guarded by mutex_
  std::atomic<bool> failed_{false};
};

}  // namespace experiments::detail

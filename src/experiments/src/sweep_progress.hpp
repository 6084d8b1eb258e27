#pragma once
// The progress of a running sweep: on a terminal, one bar redrawn in place with the ETA;
// elsewhere (logs, CI, a cluster's job output), one plain line per finished episode.
#include <chrono>
#include <cstddef>
#include <ostream>
#include <string>

namespace experiments::detail {

class SweepProgress {
 public:
  // `total` episodes to run now; `skipped` were complete already.
  SweepProgress(std::ostream* out, bool tty, std::size_t total, std::size_t skipped);

  void finished(const std::string& folder, const std::string& status, bool ok);
  void update(std::size_t running);   // redraws the bar (at most a few times a second)
  void done();                        // ends the bar's line

 private:
  std::string eta() const;            // "ETA 1:05", "" before the first episode ends
  void draw(std::size_t running);

  std::ostream* out_;
  bool tty_;
  std::size_t total_;
  std::size_t finished_ = 0;
  std::size_t failed_ = 0;
  std::size_t running_ = 0;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  std::chrono::steady_clock::time_point last_draw_{};
};

}  // namespace experiments::detail

#include "sweep_progress.hpp"

#include <cmath>
#include <cstdio>

namespace experiments::detail {

namespace {

std::string clock_text(double seconds) {
  const long s = std::lround(seconds);
  char buffer[32];
  if (s >= 3600) {
    std::snprintf(buffer, sizeof buffer, "%ld:%02ld:%02ld", s / 3600, s / 60 % 60, s % 60);
  } else {
    std::snprintf(buffer, sizeof buffer, "%ld:%02ld", s / 60, s % 60);
  }
  return buffer;
}

}  // namespace

SweepProgress::SweepProgress(std::ostream* out, bool tty, std::size_t total, std::size_t skipped)
    : out_(out), tty_(tty), total_(total) {
  if (!out_) return;
  *out_ << "sweep: " << total_ << " episode" << (total_ == 1 ? "" : "s") << " to run";
  if (skipped) *out_ << " (" << skipped << " complete already)";
  *out_ << "\n" << std::flush;
}

std::string SweepProgress::eta() const {
  if (finished_ == 0 || finished_ >= total_) return "";
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  return "ETA " + clock_text(elapsed / static_cast<double>(finished_) * static_cast<double>(total_ - finished_));
}

void SweepProgress::finished(const std::string& folder, const std::string& status, bool ok) {
  ++finished_;
  if (!ok) ++failed_;
  if (!out_) return;
  if (tty_) {
    if (!ok) *out_ << "\r\033[K" << "sweep: " << folder << ": " << status << "\n";
    draw(running_);
    return;
  }
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  *out_ << "sweep: [" << finished_ << "/" << total_ << "] " << folder << ": " << status << " (elapsed "
        << clock_text(elapsed) << (eta().empty() ? "" : ", " + eta()) << ")\n"
        << std::flush;
}

void SweepProgress::update(std::size_t running) {
  running_ = running;
  if (!out_ || !tty_) return;
  if (std::chrono::steady_clock::now() - last_draw_ < std::chrono::milliseconds(250)) return;
  draw(running);
}

void SweepProgress::draw(std::size_t running) {
  constexpr std::size_t width = 30;
  const std::size_t filled = total_ ? finished_ * width / total_ : width;
  *out_ << "\r\033[K[" << std::string(filled, '#') << std::string(width - filled, '.') << "] " << finished_ << "/"
        << total_ << " episodes, " << running << " running";
  if (failed_) *out_ << ", " << failed_ << " failed";
  if (!eta().empty()) *out_ << ", " << eta();
  *out_ << std::flush;
  last_draw_ = std::chrono::steady_clock::now();
}

void SweepProgress::done() {
  if (!out_ || !tty_) return;
  draw(0);
  *out_ << "\n" << std::flush;
}

}  // namespace experiments::detail

#include "tracing/trace_file_writer.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <utility>

#include <zstd.h>

#include "tracing/line_head.hpp"

namespace tracing {

namespace {

constexpr std::size_t kMaxQueued = 2;

TimeMs span_end(TimeMs t, TimeMs span) {
  const TimeMs k = t >= 0 ? t / span : -((-t + span - 1) / span);
  return (k + 1) * span;
}

}  // namespace

TraceFileWriter::TraceFileWriter(std::filesystem::path file, std::string name, TraceFileOptions options)
    : path_(std::move(file)), options_(options) {
  if (options_.frame_span_ms <= 0) throw std::invalid_argument("TraceFileWriter: frame_span_ms must be positive");
  file_ = std::fopen(path_.c_str(), "wb");
  if (file_ == nullptr) throw std::runtime_error(path_.string() + ": cannot create the trace");
  std::setvbuf(file_, nullptr, _IONBF, 0);  // frames are written whole
  if (options_.compression == Compression::zstd) {
    zstd_ = ZSTD_createCCtx();
    if (zstd_ == nullptr) {
      std::fclose(file_);
      throw std::runtime_error(path_.string() + ": cannot start zstd");
    }
  }
  index_.trace = std::move(name);
  index_.compression = options_.compression;
  index_.frame_span_ms = options_.frame_span_ms;
  thread_ = std::thread([this] { run(); });
}

TraceFileWriter::~TraceFileWriter() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  changed_.notify_all();
  if (thread_.joinable()) thread_.join();
  if (file_) std::fclose(file_);
  ZSTD_freeCCtx(static_cast<ZSTD_CCtx*>(zstd_));
}

void TraceFileWriter::write_line(std::string_view line) {
  std::unique_lock lock(mutex_);
  if (sealed_) return;
  throw_if_failed_locked();
  const std::optional<LineHead> head = read_head(line);
  const TimeMs t = head ? head->t : current_.info.t_max;  // a line without a time stays with its neighbours
  if (current_.info.lines > 0 &&
      (t >= current_end_ || current_.text.size() + line.size() >= options_.max_frame_bytes)) {
    cut_locked(lock);
  }
  FrameInfo& f = current_.info;
  if (f.lines == 0) {
    current_end_ = span_end(t, options_.frame_span_ms);
    f.t_first = f.t_min = f.t_max = t;
  }
  current_.text.append(line);
  current_.text += '\n';
  ++f.lines;
  f.t_min = std::min(f.t_min, t);
  f.t_max = std::max(f.t_max, t);
  if (head && head->id) {
    auto it = f.posts.find(head->ws);
    if (it == f.posts.end()) it = f.posts.emplace(std::string(head->ws), std::pair(*head->id, *head->id)).first;
    it->second.first = std::min(it->second.first, *head->id);
    it->second.second = std::max(it->second.second, *head->id);
  }
}

void TraceFileWriter::cut_locked(std::unique_lock<std::mutex>& lock) {
  changed_.wait(lock, [&] { return queue_.size() < kMaxQueued || error_; });
  if (error_) {  // nothing more reaches the file
    current_ = Frame{};
    return;
  }
  const std::size_t reserve = current_.text.size();
  queue_.push_back(std::exchange(current_, Frame{}));
  current_.text.reserve(reserve);
  changed_.notify_all();
}

void TraceFileWriter::wait_written_locked(std::unique_lock<std::mutex>& lock) {
  if (current_.info.lines > 0) cut_locked(lock);
  changed_.wait(lock, [&] { return (queue_.empty() && !writing_) || error_; });
}

void TraceFileWriter::throw_if_failed_locked() const {
  if (error_) throw std::runtime_error(*error_);
}

void TraceFileWriter::flush() {
  std::unique_lock lock(mutex_);
  if (sealed_) return;
  wait_written_locked(lock);
  throw_if_failed_locked();
}

TraceIndex TraceFileWriter::seal() {
  std::unique_lock lock(mutex_);
  if (!sealed_) wait_written_locked(lock);
  sealed_ = true;
  throw_if_failed_locked();
  return index_;
}

TraceIndex TraceFileWriter::close() {
  TraceIndex index = seal();
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  changed_.notify_all();
  if (thread_.joinable()) thread_.join();
  const bool closed = std::fclose(std::exchange(file_, nullptr)) == 0;
  if (!closed) throw std::runtime_error(path_.string() + ": cannot close the trace (" + std::string(std::strerror(errno)) + ")");
  return index;
}

std::string TraceFileWriter::encode(const std::string& text) {
  if (options_.compression == Compression::none) return text;
  std::string out(ZSTD_compressBound(text.size()), '\0');
  const std::size_t n = ZSTD_compressCCtx(static_cast<ZSTD_CCtx*>(zstd_), out.data(), out.size(), text.data(),
                                          text.size(), options_.level);
  if (ZSTD_isError(n)) throw std::runtime_error(path_.string() + ": zstd failed: " + ZSTD_getErrorName(n));
  out.resize(n);
  return out;
}

void TraceFileWriter::run() {
  std::unique_lock lock(mutex_);
  for (;;) {
    changed_.wait(lock, [&] { return !queue_.empty() || stopping_; });
    if (queue_.empty()) return;
    if (error_) {
      queue_.clear();
      changed_.notify_all();
      continue;
    }
    writing_ = true;
    Frame frame = std::move(queue_.front());
    queue_.pop_front();
    changed_.notify_all();  // room in the queue
    lock.unlock();
    std::optional<std::string> failed;
    std::size_t written = 0;
    try {
      const std::string bytes = encode(frame.text);
      written = std::fwrite(bytes.data(), 1, bytes.size(), file_);
      if (written != bytes.size()) failed = path_.string() + ": cannot write the trace (" + std::strerror(errno) + ")";
      if (!failed && options_.on_frame) options_.on_frame(frame.text);  // before writing_ ends: seal() waits for it
    } catch (const std::exception& e) {
      failed = e.what();
    }
    lock.lock();
    writing_ = false;
    if (failed) {
      if (!error_) error_ = std::move(failed);
      queue_.clear();  // what follows a lost frame is not written: the index ends before it
    } else if (!error_) {
      FrameInfo& f = frame.info;
      f.offset = index_.bytes();
      f.bytes = written;
      f.raw_bytes = frame.text.size();
      f.first_line = index_.lines();
      index_.frames.push_back(std::move(f));
    }
    changed_.notify_all();
  }
}

}  // namespace tracing

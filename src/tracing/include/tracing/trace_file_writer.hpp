#pragma once
// A trace sink that writes a trace file in frames (trace_index.hpp): each frame's lines, whole,
// zstd-compressed as one independent frame (or plain), written by a thread of the writer's
// own, so that the threads that trace only copy lines. At most two finished frames wait for
// it; a writer that falls behind holds up the tracing threads instead of growing.
//
//   TraceFileWriter w(dir / "trace.tmp.jsonl.zst", "trace.jsonl.zst");
//   agent traces into w ...
//   const TraceIndex index = w.close();    // every frame written and the file closed
//   write to_json(index) to trace.index.json, rename the trace to its final name
//
// The same lines give the same bytes (frames are cut by the lines' times, zstd runs on one
// thread), so a lockstep episode's compressed trace is as reproducible as its lines.
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <thread>

#include "cranium/trace.hpp"
#include "tracing/trace_index.hpp"

namespace tracing {

struct TraceFileOptions {
  Compression compression = Compression::zstd;
  TimeMs frame_span_ms = 2000;                 // a frame holds lines of one span of this length
  std::size_t max_frame_bytes = 16u << 20;     // or is cut when its lines reach this size
  int level = 1;                               // zstd's; 1 compressed this project's traces best per CPU second
  // Called on the writing thread with each frame's lines (newline-terminated) once the frame is
  // in the file, frames in file order; not for a frame that could not be written. seal() and
  // close() return after the last call. It must not throw (the episode's report summary: its
  // own errors stay inside it).
  std::function<void(const std::string& lines)> on_frame;
};

class TraceFileWriter final : public cranium::TraceSink {
 public:
  // Creates `file` (emptied). `name` is the file's final name, recorded in the index.
  // Throws std::runtime_error naming the file if it cannot be created.
  TraceFileWriter(std::filesystem::path file, std::string name, TraceFileOptions options = {});
  ~TraceFileWriter() override;  // stops the thread; errors are lost here (close() reports them)
  TraceFileWriter(const TraceFileWriter&) = delete;
  TraceFileWriter& operator=(const TraceFileWriter&) = delete;

  // Throws std::runtime_error naming the file once a write has failed.
  void write_line(std::string_view line) override;
  // Ends the current frame and waits until every frame so far is in the file.
  void flush() override;
  // flush(); lines written afterwards are dropped (a hung thread may still be tracing). The
  // file stays open. Returns the index of what is in the file.
  TraceIndex seal();
  // seal(), stops the thread and closes the file, checking that every write and the close
  // succeeded (else std::runtime_error naming the file).
  TraceIndex close();

 private:
  struct Frame {
    std::string text;
    FrameInfo info;
  };
  void cut_locked(std::unique_lock<std::mutex>& lock);
  void wait_written_locked(std::unique_lock<std::mutex>& lock);
  void throw_if_failed_locked() const;
  void run();                                   // the writing thread
  std::string encode(const std::string& text);  // the writing thread's

  const std::filesystem::path path_;
  const TraceFileOptions options_;
  std::FILE* file_ = nullptr;
  void* zstd_ = nullptr;                        // ZSTD_CCtx, the writing thread's

  std::mutex mutex_;
  std::condition_variable changed_;             // a frame was queued or written, or stopping
  Frame current_;                               // the frame being filled
  TimeMs current_end_ = 0;                      // its span's end
  std::deque<Frame> queue_;                     // finished frames, oldest first
  bool writing_ = false;                        // the thread holds a frame taken from queue_
  bool sealed_ = false;
  bool stopping_ = false;
  std::optional<std::string> error_;
  TraceIndex index_;                            // the frames written so far
  std::thread thread_;                          // last: starts when the rest is ready
};

}  // namespace tracing

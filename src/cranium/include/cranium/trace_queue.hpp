#pragma once
// A trace sink that formats later, on a thread its owner gives it. Formatting a workspace's
// lines (a few hundred thousand a minute of an episode) is most of what tracing costs, and it
// runs under the workspace's lock on the thread that commits. Workspaces that trace into a
// TraceQueue (directly, or through a sink whose queue() returns one) only record their frequent
// events (posts, drops, dispatches, forwards, competitions: the values each line needs, and the
// item of a post); run(), on the owner's thread, formats them and passes the lines on to `out`
// in the order they were written, with the lines written as text (write_line()) in their places.
// The bytes are those a workspace tracing into `out` itself would have written.
//
//   TraceQueue queue(file_sink);
//   std::thread formatter([&] { queue.run(); });
//   ... workspaces built with set_trace(&queue) ...
//   queue.close();      // every line is in file_sink; run() returns
//   formatter.join();
//
// CRANIUM starts no thread for it. Without one (or when the formatter falls behind), the writer
// that finds `capacity` lines waiting formats them itself, before its line: memory stays bounded
// and nothing waits for a thread that may not exist. flush() and close() format what is waiting
// on the caller's thread.
//
// Since a post is formatted after it was committed, its payload's describe() runs on another
// thread than the post (items are immutable once committed: describe() only reads), and the
// item lives until its line is formatted. Dimension names and item types (their names) must
// outlive the lines: literals, as Dimension's own comment asks, and type_of<T>()'s statics; a
// type made at run time must live until the queue is flushed or closed.
//
// Errors: the first exception that formatting or `out` throws is kept (error()); the lines after
// it are dropped, and flush() throws it. Nothing of it reaches a workspace.
#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "cranium/trace.hpp"

namespace cranium {

namespace detail {
class TraceRecords;
class TraceWriter;
}  // namespace detail

class TraceQueue final : public TraceSink {
 public:
  static constexpr std::size_t kDefaultCapacity = 4096;  // lines; posts among them keep their items

  // `out` must outlive the queue. Throws std::invalid_argument if capacity is 0.
  explicit TraceQueue(TraceSink& out, std::size_t capacity = kDefaultCapacity);
  // close(), errors lost; the thread running run() must have returned (close() makes it).
  ~TraceQueue() override;
  TraceQueue(const TraceQueue&) = delete;
  TraceQueue& operator=(const TraceQueue&) = delete;

  void write_line(std::string_view json_object) override;  // copied; in its place among the lines
  // Every line written before it formatted and passed to `out`, then out.flush(). Throws the
  // kept error (std::runtime_error) once there is one; what out.flush() throws goes on.
  void flush() override;
  TraceQueue* queue() override { return this; }

  // The formatting thread's loop: formats the lines as they come, until close(). Any thread,
  // any number of them (one formats at a time); returns at once after close().
  void run();
  // Every line written so far formatted and passed to `out` (not flushed); lines written from
  // now on are dropped (a thread that hung in a processor may still trace); run() returns.
  void close();

  std::optional<std::string> error() const;  // the first exception's what()
  bool failed() const;                       // error() is set; lock-free

 private:
  friend class detail::TraceWriter;
  // For a workspace's TraceWriter: the records to append to, the queue locked until
  // end_records() (which may format a full queue, on the caller's thread).
  detail::TraceRecords* begin_records();  // null once closed or failed (unlocked then)
  void end_records();

  struct State;
  const std::unique_ptr<State> state_;
};

}  // namespace cranium

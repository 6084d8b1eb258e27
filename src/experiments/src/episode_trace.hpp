#pragma once
// The sink the agent writes its trace to, and the episode's own lines in it. The trace goes to
// trace.jsonl.zst (or, with trace.format jsonl, trace.jsonl) under its temporary name, in
// frames indexed by trace.index.json (src/tracing); commit() puts both in place. At the standard
// level and above the episode adds, in workspace "episode":
//   {"t":..,"ws":"episode","ev":"ground_truth","pose":[x,y,theta]}       every 100 ms simulated
//   {"t":..,"ws":"episode","ev":"map","origin":[x,y],"resolution":r,"width":w,"height":h,
//    "cells":"<runs>"}                                                   every 2 s when it changed
// (the robot's own map cropped to its known cells, rows from the origin up; runs of "<n>u"
// unknown, "<n>f" free, "<n>o" occupied cells). The sink also watches for processor errors: in
// free-running scheduling a processor's exception stays on its worker thread (CRANIUM counts it
// and traces an "error" line); this is where the runner learns of it and ends the episode as a
// model error. A write that fails (a full disk) is an io_error(), never an exception into the
// agent: the lines after it are dropped and the trace is not committed.
//
// The lines are formatted on a thread of the trace's own (a cranium::TraceQueue's formatter):
// the workspaces only record their frequent events, under their locks, and the lines reach the
// file in the order they were written, byte for byte what formatting them at once gave. Error
// lines are watched as they are written (the runner asks after every cycle), the post
// expectations and the file as the lines are formatted; commit() formats what is left first.
#include <atomic>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "cera/occupancy_grid.hpp"
#include "cranium/trace.hpp"
#include "cranium/trace_queue.hpp"
#include "episode_expectations.hpp"
#include "report_data.hpp"
#include "experiments/scenario.hpp"
#include "robots/pose.hpp"
#include "tracing/trace_file_writer.hpp"

namespace experiments::detail {

// The workspace events each trace level asks for (errors always, for the watch).
std::uint32_t trace_events(TraceLevel level);

// The trace file's name in an episode folder.
std::string_view trace_file_name(TraceFormat format);

// The map line's "cells" (see above) of `grid`, cropped to its known cells; nullopt if none is.
struct MapCells {
  double origin_x = 0.0, origin_y = 0.0, resolution = 0.0;
  int width = 0, height = 0;
  std::string runs;
};
std::optional<MapCells> map_cells(const cera::OccupancyGrid& grid);

class EpisodeTrace final : public cranium::TraceSink {
 public:
  // Creates the trace file (empty) in `dir` under its temporary name; the lines go into it
  // unless the level is none. The post expectations among `expectations` watch the lines.
  // `summarize`: build the report's trace summary from the lines as they are written.
  EpisodeTrace(const std::filesystem::path& dir, TraceLevel level, TraceFormat format,
               const std::vector<Expectation>& expectations = {}, bool summarize = false);
  ~EpisodeTrace() override;  // stops the formatting thread (the lines not committed stay temporary)
  EpisodeTrace(const EpisodeTrace&) = delete;
  EpisodeTrace& operator=(const EpisodeTrace&) = delete;
  void write_line(std::string_view json_object) override;
  void flush() override;
  cranium::TraceQueue* queue() override { return &queue_; }
  // Every line so far into the file, then the file and its index under their final names.
  // `close`: close the file; false when a hung thread may still write (later lines are dropped).
  // Once a write failed (now or before) neither is committed, their temporary files are removed
  // and io_error() says why.
  void commit(bool close);

  // The episode's own lines (above); each is called from one thread only.
  void ground_truth(TimeMs t, const robots::Pose2D& pose);  // the physics thread
  void map(TimeMs t, const std::shared_ptr<const cera::OccupancyGrid>& grid);  // the CERA thread

  // The report's trace summary of every line in the committed trace; null unless summarize was
  // asked for, commit() put the trace in place and the summary took every line.
  EpisodeSummary* report_summary();

  // "<final trace path>: REASON" once a write failed. Thread-safe.
  std::optional<std::string> io_error() const;
  bool failed() const { return failed_.load() || queue_.failed(); }  // io_error() is set; lock-free

  // "<processor> in <workspace>: <what>" of the first error line, if any. Thread-safe.
  std::optional<std::string> first_processor_error() const;
  // PostWatch::first_matches(). Thread-safe.
  std::vector<std::optional<TimeMs>> first_posts() const { return posts_.first_matches(); }

 private:
  // The formatted lines, in order, on the formatting thread: the post watch, then the file.
  class Lines final : public cranium::TraceSink {
   public:
    explicit Lines(EpisodeTrace& trace) : trace_(trace) {}
    void write_line(std::string_view json_object) override;
    void flush() override;

   private:
    EpisodeTrace& trace_;
  };
  void write_failed(const std::string& what);
  void stop_formatting();  // every line so far formatted, the thread ended

  std::filesystem::path dir_;
  std::string name_;
  bool episode_lines_;
  std::unique_ptr<EpisodeSummary> summary_;      // before file_: its thread feeds the summary
  bool committed_ = false;
  std::optional<tracing::TraceFileWriter> file_;  // none at trace level none: no trace files at all
  PostWatch posts_;
  mutable std::mutex mutex_;
  std::optional<std::string> error_;
  std::optional<std::string> io_error_;          // guarded by mutex_
  std::atomic<bool> failed_{false};
  TimeMs next_ground_truth_ms_ = 0;
  TimeMs next_map_ms_ = 0;
  std::shared_ptr<const cera::OccupancyGrid> last_map_;
  Lines lines_{*this};
  cranium::TraceQueue queue_{lines_};  // into lines_
  std::thread formatter_;              // last: runs queue_.run() once the rest is ready (none at
                                       // trace level none: commit() formats its few lines)
};

}  // namespace experiments::detail

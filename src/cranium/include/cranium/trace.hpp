#pragma once
// Trace sinks receive one JSON object per line: posts, activation changes, wins, context
// and parameter commands, dispatches, evictions. Layers above CRANIUM (CERA) write their own
// events to the same sink. Sinks are thread-safe.
//
// Trace format (JSON Lines). Every line is one object whose first three fields are
//   "t"  agent time in ms (the workspace clock when the line was written)
//   "ws" the workspace's name
//   "ev" the event, one of the following; its other fields, in this order:
//
//   post        an item was committed                                     (kTracePost)
//               "id" item id, "type" type name, "by" producer (processor, outside source or
//               "link:<workspace>"), "activation" at commit, "salience", "signal" (only
//               when not none: "match", "mismatch", "novelty"), "from" provenance ids (array,
//               may be empty), "j" referents as [[x,y,z],...], "time" the index's time (ms;
//               only when it differs from the line's "t": by default an item is indexed
//               at the time it is posted), "dims" {name: value} (only when the index has named dimensions), "data" the
//               payload's describe() fields (object, may be empty)
//   activation  after a context command: "items" [[id, activation], ...], every live item,
//               oldest first                                              (kTraceActivation)
//   win         the winner set changed: "winners" [[id, activation], ...], in rank order;
//               an empty array when nothing wins any more                 (kTraceWin)
//   context     a context command was applied: "target" {"j", "time" if set, "dims" if
//               any}, "weights" {"location", "time", "dims" if any}, "metric" ("euclidean"
//               or "bearing"), "kernel" ("inverse", "gaussian" or "linear"), "scale"
//                                                                         (kTraceCommand)
//   params      a parameter command was applied: only the fields it set, among
//               "item_threshold", "processor_threshold", "decay_rate_per_s", "capacity",
//               "winners_per_cycle", "item_ttl_ms"                        (kTraceCommand)
//   dispatch    a processor was handed input: "proc" its name, "activation" the processor's
//               activation, "inputs" the item ids, in the order given     (kTraceDispatch)
//   evict       an item was dropped for capacity: "id", "type", "activation"  (kTraceDrop)
//   expire      an item was dropped for age: "id", "type"                 (kTraceDrop)
//   forward     an item was sent over a link: "id" (here), "type", "to" the target
//               workspace, "policy" ("every_item" or "winners"); the copy's own post line,
//               in the target, has "by":"link:<this workspace>" and "from":[id]
//                                                                         (kTraceForward)
//   error       a processor threw: "proc", "what" the exception's message (kTraceError)
//   competition one line per cycle: the competition for explicit content  (kTraceCompetition)
//               "threshold" the item threshold, "j" the referents of the context command in
//               force ([] when there is none), "winners" the winners' ids in rank order,
//               "candidates" {type: {"n": how many of that type competed, "best": [[id,
//               activation], ...] its best two (more if more of them won), highest first}}
//               for each type that had candidates, in the workspace's type order. Activations here are as
//               the competition saw them (after context modulation and decay), rounded to 3
//               decimals.
//
// Numbers are in their shortest round-trip form (NaN and infinities as null), ids are
// unsigned 64-bit integers (the workspace id is in the top 16 bits), strings are escaped as
// JSON requires. In rounds scheduling, the same input (posts, commands, clock values) gives
// byte-identical lines whatever the executor and its worker count.
#include <cstdint>
#include <cstdio>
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
  kTraceForward = 1u << 6,     // items sent over links
  kTraceError = 1u << 7,       // exceptions thrown by processors
  kTraceCompetition = 1u << 8, // one line per cycle: candidates, winners, context, threshold
  kTraceAll = 0xffffffffu,
};

class TraceQueue;  // cranium/trace_queue.hpp

class TraceSink {
 public:
  virtual ~TraceSink() = default;
  virtual void write_line(std::string_view json_object) = 0;  // without the newline
  virtual void flush() {}
  // A sink whose lines go through a TraceQueue returns it: workspaces then record their
  // frequent events there, to be formatted on the queue's thread, and write only their rare
  // lines (and the layers above theirs) through write_line(). Null: every line is formatted
  // when it happens and given to write_line().
  virtual TraceQueue* queue() { return nullptr; }
};

// Appends lines to a file. Throws std::runtime_error naming the path if it cannot be opened
// or written. Lines are collected in memory and written in large blocks (a trace line costs a
// copy, not a system call); flush() and the destructor write what is collected.
class JsonLinesFileSink final : public TraceSink {
 public:
  explicit JsonLinesFileSink(const std::string& path);
  ~JsonLinesFileSink() override;  // writes what is collected; errors are lost here
  JsonLinesFileSink(const JsonLinesFileSink&) = delete;
  JsonLinesFileSink& operator=(const JsonLinesFileSink&) = delete;
  void write_line(std::string_view json_object) override;
  void flush() override;

 private:
  void write_out_locked();  // the collected lines to the file
  std::mutex mutex_;
  std::FILE* file_ = nullptr;
  std::string pending_;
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

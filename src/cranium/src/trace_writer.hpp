#pragma once
// A workspace's trace lines (the format is documented in cranium/trace.hpp). Callers ask
// wants(event) first, so that with no sink, or with the event filtered out, nothing is
// recorded or formatted at all. The frequent events are records (trace_records.hpp): into the
// sink's TraceQueue if it has one, to be formatted on its thread, else formatted at once; the
// rare ones (activations, wins, commands, errors) are formatted at once and go through the
// sink's write_line() (where a sink may watch them as they happen: the episode's watch for
// errors). Not thread-safe: the workspace holds its lock around every call.
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>

#include "cranium/clock.hpp"
#include "cranium/item.hpp"
#include "cranium/json_writer.hpp"
#include "cranium/trace.hpp"
#include "cranium/trace_queue.hpp"
#include "cranium/workspace.hpp"
#include "trace_records.hpp"

namespace cranium::detail {

class TraceWriter {
 public:
  TraceWriter(TraceSink* sink, std::uint32_t events, const std::string& workspace, const AgentClock& clock);

  bool wants(std::uint32_t event) const { return sink_ != nullptr && (events_ & event) != 0; }

  // recorded (names: kept for the process's life, see trace_records.hpp)
  void post(const ItemPtr& item, double activation);
  void evict(const ContentItem& item, double activation);
  void expire(const ContentItem& item);
  void dispatch(std::string_view processor, double activation, std::span<const ItemView> inputs);
  void forward(const ContentItem& item, std::string_view target, LinkPolicy policy);
  void competition(double threshold, const std::optional<ContextCommand>& context,
                   std::span<const ItemView> winners, std::span<const CompetingType> types);

  // formatted at once
  void activations(std::span<const std::pair<ItemId, double>> items);
  void win(std::span<const ItemView> winners);
  void context(const ContextCommand& command);
  void parameters(const ParameterCommand& command);
  void error(std::string_view processor, std::string_view what);

 private:
  // add(records, head) records one line: in the queue, or here, formatted and written at once.
  // Whatever throws (a payload's describe(), the sink, memory), the queue is unlocked and
  // holds no part of the line, and the writer's own records are empty for the next line.
  template <class Add>
  void record(Add&& add) {
    const LineHead head{clock_.now(), workspace_};
    if (queue_ != nullptr) {
      if (TraceRecords* queued = queue_->begin_records()) {
        const TraceRecords::Mark before = queued->mark();
        try {
          add(*queued, head);
        } catch (...) {
          queued->truncate(before);
          queue_->end_records();
          throw;
        }
        queue_->end_records();
      }
      return;
    }
    struct ClearAfter {
      TraceRecords& records;
      ~ClearAfter() { records.clear(); }
    } clear_after{now_};
    add(now_, head);
    now_.write_to(*sink_, out_);
  }
  JsonWriter& begin(std::string_view event);
  void end();

  TraceSink* sink_;
  TraceQueue* queue_;
  std::uint32_t events_;
  std::string_view workspace_;  // kept for the process's life (producer_name())
  const AgentClock& clock_;
  TraceRecords now_;  // without a queue: the one line being formatted
  JsonWriter out_;    // reused, so a line costs no allocation once the buffer has grown
};

}  // namespace cranium::detail

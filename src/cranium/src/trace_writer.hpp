#pragma once
// Formats a workspace's trace lines (the format is documented in cranium/trace.hpp). Callers
// ask wants(event) first, so that with no sink, or with the event filtered out, no line is
// formatted at all. Not thread-safe: the workspace holds its lock around every call.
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
#include "cranium/workspace.hpp"

namespace cranium::detail {

// One competing type in a competition record: its name, how many items of it competed, and
// its best ones with their activations, highest first.
struct CompetingType {
  std::string_view type;
  std::size_t count = 0;
  std::span<const std::pair<ItemId, double>> best;
};

class TraceWriter {
 public:
  TraceWriter(TraceSink* sink, std::uint32_t events, const std::string& workspace,
              const AgentClock& clock)
      : sink_(sink), events_(events), workspace_(workspace), clock_(clock) {}

  bool wants(std::uint32_t event) const { return sink_ != nullptr && (events_ & event) != 0; }

  void post(const ContentItem& item, double activation);
  void activations(std::span<const std::pair<ItemId, double>> items);
  void win(std::span<const ItemView> winners);
  void context(const ContextCommand& command);
  void parameters(const ParameterCommand& command);
  void dispatch(std::string_view processor, double activation, std::span<const ItemView> inputs);
  void evict(const ContentItem& item, double activation);
  void expire(const ContentItem& item);
  void forward(const ContentItem& item, std::string_view target, LinkPolicy policy);
  void error(std::string_view processor, std::string_view what);
  void competition(double threshold, const std::optional<ContextCommand>& context,
                   std::span<const ItemView> winners, std::span<const CompetingType> types);

 private:
  JsonWriter& begin(std::string_view event);
  void end();
  void referents(const ContextIndex* index);  // "j": [[x,y,z], ...], empty without an index
  // "j", "time" and "dims" fields; "time" is left out when asked and equal to the line's "t"
  void index(const ContextIndex& index, bool time_unless_line_time);

  TraceSink* sink_;
  std::uint32_t events_;
  const std::string& workspace_;
  const AgentClock& clock_;
  TimeMs line_time_ = 0;  // the current line's "t"
  JsonWriter out_;  // reused, so a line costs no allocation once the buffer has grown
};

}  // namespace cranium::detail

#pragma once
// Formats a workspace's trace lines (the format is documented in cranium/trace.hpp). Callers
// ask wants(event) first, so that with no sink, or with the event filtered out, no line is
// formatted at all. Not thread-safe: the workspace holds its lock around every call.
// To a sink that formats_later(), posts, drops, forwards, dispatches and competition records go
// as line makers that hold their values (the item itself, for a post), formatted on the sink's
// thread.
#include <cstdint>
#include <memory>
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
      : sink_(sink),
        events_(events),
        workspace_(workspace),
        clock_(clock),
        later_(sink != nullptr && sink->formats_later()),
        name_(later_ ? std::make_shared<const std::string>(workspace) : nullptr) {}

  bool wants(std::uint32_t event) const { return sink_ != nullptr && (events_ & event) != 0; }

  void post(const ItemPtr& item, double activation);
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
  // The line `format(out, workspace name)` writes: now, or on the sink's thread when it
  // formats later (`format` then holds copies of everything it shows).
  template <class Format>
  void emit(Format format);

  TraceSink* sink_;
  std::uint32_t events_;
  const std::string& workspace_;
  const AgentClock& clock_;
  bool later_;                               // the sink formats_later()
  std::shared_ptr<const std::string> name_;  // the workspace's name, for lines formatted later
  TimeMs line_time_ = 0;  // the current line's "t"
  JsonWriter out_;  // reused, so a line costs no allocation once the buffer has grown
};

}  // namespace cranium::detail

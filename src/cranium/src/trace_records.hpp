#pragma once
// A workspace's frequent trace lines (posts, drops, dispatches, forwards, competitions: nearly
// all of a trace's lines) as records: the few values each line needs, stored as they happen,
// formatted later, in the order they were recorded, into the bytes the line would have had at
// once. The workspace records under its lock; the formatting may run on another thread (a
// TraceQueue's, cranium/trace_queue.hpp). Already formatted lines (the workspace's rare events,
// the layers above) are records too, so that one sequence keeps every line's place.
//
// What a record refers to must outlive its formatting: a post keeps its item (items are
// immutable once committed, and the payload's describe() only reads it); names are those kept
// for the process's life (producer_name()), type names and dimension names (literals). A record
// costs no allocation once the storage has grown.
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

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

// A line's "t" and "ws".
struct LineHead {
  TimeMs t = 0;
  std::string_view ws;
};

class TraceRecords {
 public:
  void post(LineHead h, ItemPtr item, double activation);
  void evict(LineHead h, ItemId id, std::string_view type, double activation);
  void expire(LineHead h, ItemId id, std::string_view type);
  void dispatch(LineHead h, std::string_view processor, double activation, std::span<const ItemView> inputs);
  void forward(LineHead h, ItemId id, std::string_view type, std::string_view target, LinkPolicy policy);
  void competition(LineHead h, double threshold, const ContextIndex* context, std::span<const ItemView> winners,
                   std::span<const CompetingType> types);
  void line(std::string_view json_object);  // copied

  std::size_t size() const { return records_.size(); }
  bool empty() const { return records_.empty(); }
  // Formats the records in order, each into `out` and then to sink.write_line().
  void write_to(TraceSink& sink, JsonWriter& out) const;
  // Lets go of the records (and the items they keep); the storage stays.
  void clear();
  // Where the records end now, and taking back what was recorded since: a record whose
  // recording threw (out of memory) is taken back whole, never left half written.
  struct Mark {
    std::size_t records, words, text;
  };
  Mark mark() const { return {records_.size(), words_.size(), text_.size()}; }
  void truncate(Mark m);
  void swap(TraceRecords& other) noexcept;

 private:
  enum class Kind : std::uint8_t { line, post, evict, expire, dispatch, forward, competition };
  struct Record {
    Kind kind = Kind::line;
    LinkPolicy policy = LinkPolicy::every_item;
    TimeMs t = 0;
    std::string_view ws;
    std::string_view name;    // the type (evict, expire, forward) or the processor (dispatch)
    std::string_view target;  // forward
    ItemPtr item;             // post
    ItemId id = 0;
    double value = 0.0;       // the activation, or the competition's threshold
    std::uint32_t first = 0;  // the record's span of words_ (or, for a line, of text_)
    std::uint32_t count = 0;
  };
  // The spans' values: each is read as what it was written as.
  union Word {
    std::uint64_t u;
    double d;
    const char* s;
  };
  Record& add(Kind kind, LineHead h);
  void push(std::uint64_t u) { words_.push_back(Word{.u = u}); }
  void push_double(double d) { words_.push_back(Word{.d = d}); }
  void push_name(std::string_view s);
  void format(const Record& r, JsonWriter& out) const;
  void format_competition(const Record& r, JsonWriter& out) const;

  std::vector<Record> records_;
  std::vector<Word> words_;
  std::string text_;
};

}  // namespace cranium::detail

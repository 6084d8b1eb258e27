#include "tracing/trace_reader.hpp"

#include <algorithm>
#include <fstream>
#include <future>
#include <sstream>

#include <zstd.h>

namespace tracing {

namespace {

constexpr std::size_t kCachedFrames = 8;

// An index holds a few hundred bytes a frame (a frame spans 2 s): 64 MiB is days of episode.
constexpr std::uintmax_t kMaxIndexBytes = std::uintmax_t{64} << 20;

// The size of `path` if it is a regular file; a device (/dev/zero), a FIFO or a folder would
// never end, block the reader, or say nothing useful, and is refused before it is opened.
std::uintmax_t regular_file_size(const std::filesystem::path& path, const std::string& what) {
  std::error_code ec;
  const std::filesystem::file_status st = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(st)) throw TraceError(path.string() + ": cannot open (" + what + ")");
  if (!std::filesystem::is_regular_file(st)) {
    const char* kind = std::filesystem::is_directory(st) ? "a folder" : std::filesystem::is_fifo(st) ? "a FIFO" : "a device";
    throw TraceError(path.string() + ": is " + kind + ", not a file (" + what + ")");
  }
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec) throw TraceError(path.string() + ": cannot open (" + ec.message() + ")");
  return size;
}

std::string read_text(const std::filesystem::path& path) {
  const std::string what = "the trace's index; `cera run` writes it beside the trace";
  const std::uintmax_t size = regular_file_size(path, what);
  if (size > kMaxIndexBytes) {
    throw TraceError(path.string() + ": is " + std::to_string(size) + " bytes, more than the " +
                     std::to_string(kMaxIndexBytes) + " allowed (" + what + ")");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw TraceError(path.string() + ": cannot open (" + what + ")");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Calls fn for each line of `text` from `offset`; false if fn stopped.
bool each_line(const std::string& text, std::size_t offset, const std::filesystem::path& file,
               const LineVisitor& fn) {
  while (offset < text.size()) {
    const std::size_t end = text.find('\n', offset);
    const std::string_view line(text.data() + offset, (end == std::string::npos ? text.size() : end) - offset);
    const std::optional<LineHead> head = read_head(line);
    if (!head) throw TraceError(file.string() + ": expected a trace line ({\"t\":..,\"ws\":..,\"ev\":..), got '" +
                                std::string(line.substr(0, 60)) + "'");
    if (!fn(line, *head)) return false;
    if (end == std::string::npos) break;
    offset = end + 1;
  }
  return true;
}

}  // namespace

TraceReader::TraceReader(const std::filesystem::path& dir) : index_path_(dir / kIndexName) {
  const std::string text = read_text(index_path_);
  try {
    index_ = parse_index(text);
  } catch (const std::invalid_argument& e) {
    throw TraceError(index_path_.string() + ": " + e.what());
  }
  trace_path_ = dir / index_.trace;
  posts_.resize(index_.frames.size());
  const std::uintmax_t size = regular_file_size(trace_path_, "the trace its index " + index_path_.string() + " names");
  if (size < index_.bytes()) {
    throw TraceError(trace_path_.string() + ": truncated: " + std::to_string(size) + " bytes, its index expects " +
                     std::to_string(index_.bytes()));
  }
  if (size > index_.bytes()) {
    throw TraceError(trace_path_.string() + ": " + std::to_string(size) + " bytes, its index expects " +
                     std::to_string(index_.bytes()) + " (not the file the index was written for)");
  }
}

const TraceReader::Cached& TraceReader::cached(std::size_t i) const {
  if (i >= index_.frames.size()) throw std::out_of_range("TraceReader: no frame " + std::to_string(i));
  if (const auto it = cache_.find(i); it != cache_.end()) {
    recent_.remove(i);
    recent_.push_front(i);
    return it->second;
  }
  return keep(i, load(i));
}

std::string TraceReader::load(std::size_t i) const {
  const FrameInfo& f = index_.frames[i];
  const std::string where = trace_path_.string() + ": frame " + std::to_string(i) + " at byte " + std::to_string(f.offset);
  std::string stored(f.bytes, '\0');
  std::ifstream in(trace_path_, std::ios::binary);
  in.seekg(static_cast<std::streamoff>(f.offset));
  in.read(stored.data(), static_cast<std::streamsize>(stored.size()));
  if (!in) throw TraceError(where + ": cannot read it");
  std::string text;
  if (index_.compression == Compression::zstd) {
    const unsigned long long size = ZSTD_getFrameContentSize(stored.data(), stored.size());
    if (size != f.raw_bytes) throw TraceError(where + ": expected a zstd frame of " + std::to_string(f.raw_bytes) + " bytes");
    text.resize(f.raw_bytes);
    const std::size_t n = ZSTD_decompress(text.data(), text.size(), stored.data(), stored.size());
    if (ZSTD_isError(n)) throw TraceError(where + ": " + ZSTD_getErrorName(n));
    if (n != f.raw_bytes) throw TraceError(where + ": expected " + std::to_string(f.raw_bytes) + " bytes of lines");
  } else {
    text = std::move(stored);
  }
  if (!text.empty() && text.back() != '\n') throw TraceError(where + ": expected whole lines");
  return text;
}

const TraceReader::Cached& TraceReader::keep(std::size_t i, std::string text) const {
  if (cache_.size() >= kCachedFrames) {
    cache_.erase(recent_.back());
    recent_.pop_back();
  }
  recent_.push_front(i);
  return cache_[i] = Cached{std::make_shared<const std::string>(std::move(text))};
}

std::shared_ptr<const std::string> TraceReader::frame(std::size_t i) const { return cached(i).text; }

std::optional<TraceReader::Position> TraceReader::seek(TimeMs t) const {
  // every line of the frames before the first with t_max >= t is earlier than t
  const auto& frames = index_.frames;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    if (frames[i].t_max < t) continue;
    const std::shared_ptr<const std::string> text = frame(i);
    std::optional<Position> found;
    std::size_t offset = 0;
    each_line(*text, 0, trace_path_, [&](std::string_view line, const LineHead& h) {
      if (h.t >= t) {
        found = Position{i, offset};
        return false;
      }
      offset += line.size() + 1;
      return true;
    });
    if (found) return found;
  }
  return std::nullopt;
}

void TraceReader::scan_from(Position from, const LineVisitor& fn) const {
  // the next frame is read and decompressed on another thread while fn takes this one's lines
  std::future<std::string> next;
  const auto prefetch = [&](std::size_t i) {
    if (i < index_.frames.size() && !cache_.contains(i)) next = std::async(std::launch::async, [this, i] { return load(i); });
  };
  prefetch(from.frame);
  for (std::size_t i = from.frame; i < index_.frames.size(); ++i) {
    const std::shared_ptr<const std::string> text = next.valid() ? keep(i, next.get()).text : frame(i);
    prefetch(i + 1);
    const std::size_t start = i == from.frame ? from.offset : 0;
    if (start != 0 || posts_[i]) {
      if (!each_line(*text, start, trace_path_, fn)) return;
      continue;
    }
    // a whole frame: its posts are noted on the way
    auto posts = std::make_shared<PostOffsets>();
    std::size_t offset = 0;
    const bool go_on = each_line(*text, 0, trace_path_, [&](std::string_view line, const LineHead& h) {
      if (h.id) posts->emplace(*h.id, offset);
      offset += line.size() + 1;
      return fn(line, h);
    });
    if (!go_on) return;
    posts_[i] = std::move(posts);
  }
}

void TraceReader::scan(TimeMs t0, TimeMs t1, const LineVisitor& fn) const {
  if (t1 < t0) return;
  for (std::size_t i = 0; i < index_.frames.size(); ++i) {
    const FrameInfo& f = index_.frames[i];
    if (f.t_max < t0 || f.t_min > t1) continue;
    const std::shared_ptr<const std::string> text = frame(i);
    const bool go_on = each_line(*text, 0, trace_path_, [&](std::string_view line, const LineHead& h) {
      return h.t < t0 || h.t > t1 || fn(line, h);
    });
    if (!go_on) return;
  }
}

const TraceReader::PostOffsets& TraceReader::posts_of(std::size_t i) const {
  if (!posts_[i]) {
    const Cached& c = cached(i);
    auto posts = std::make_shared<PostOffsets>();
    std::size_t offset = 0;
    each_line(*c.text, 0, trace_path_, [&](std::string_view line, const LineHead& h) {
      if (h.id) posts->emplace(*h.id, offset);
      offset += line.size() + 1;
      return true;
    });
    posts_[i] = std::move(posts);
  }
  return *posts_[i];
}

std::optional<std::string> TraceReader::find_post(std::uint64_t id) const {
  for (std::size_t i = 0; i < index_.frames.size(); ++i) {
    if (!index_.frames[i].holds_post(id)) continue;
    const auto& posts = posts_of(i);
    const auto it = posts.find(id);
    if (it == posts.end()) continue;
    const std::string& text = *cached(i).text;
    const std::size_t end = text.find('\n', it->second);
    return text.substr(it->second, end - it->second);
  }
  return std::nullopt;
}

std::unordered_map<std::uint64_t, std::string> TraceReader::find_posts(std::span<const std::uint64_t> ids) const {
  // each id waits at the next frame that may hold it (find_post's order), frames taken in turn
  const auto& frames = index_.frames;
  const auto next_candidate = [&](std::uint64_t id, std::size_t from) {
    std::size_t i = from;
    while (i < frames.size() && !frames[i].holds_post(id)) ++i;
    return i;
  };
  std::vector<std::vector<std::uint64_t>> waiting(frames.size());
  for (const std::uint64_t id : ids) {
    if (const std::size_t i = next_candidate(id, 0); i < frames.size()) waiting[i].push_back(id);
  }
  std::unordered_map<std::uint64_t, std::string> found;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    if (waiting[i].empty()) continue;
    const auto& posts = posts_of(i);
    const std::string& text = *cached(i).text;
    for (const std::uint64_t id : waiting[i]) {
      if (found.contains(id)) continue;  // asked twice
      const auto it = posts.find(id);
      if (it == posts.end()) {
        if (const std::size_t next = next_candidate(id, i + 1); next < frames.size()) waiting[next].push_back(id);
        continue;
      }
      const std::size_t end = text.find('\n', it->second);
      found.emplace(id, text.substr(it->second, end - it->second));
    }
    std::vector<std::uint64_t>().swap(waiting[i]);
  }
  return found;
}

std::string_view item_type(std::string_view line, const LineHead& head) {
  if (head.ev != "post" && head.ev != "evict" && head.ev != "expire" && head.ev != "forward") return {};
  constexpr std::string_view key = ",\"type\":\"";
  const std::size_t at = line.find(key);  // right after "id", before any payload field
  if (at == std::string_view::npos) return {};
  const std::size_t begin = at + key.size();
  const std::size_t end = line.find('"', begin);
  return end == std::string_view::npos ? std::string_view() : line.substr(begin, end - begin);
}

}  // namespace tracing

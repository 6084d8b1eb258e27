#include "episode_trace.hpp"

#include <cerrno>
#include <cstring>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "cranium/json_writer.hpp"
#include "experiments/output_files.hpp"

namespace experiments::detail {

namespace {

constexpr TimeMs kGroundTruthPeriodMs = 100;
constexpr TimeMs kMapPeriodMs = 2000;

tracing::TraceFileOptions file_options(TraceFormat format, EpisodeSummary* summary) {
  tracing::TraceFileOptions o;
  if (summary) o.on_frame = [summary](const std::string& lines) { summary->frame(lines); };
  o.compression = format == TraceFormat::jsonl ? tracing::Compression::none : tracing::Compression::zstd;
  return o;
}

char cell_code(const cera::OccupancyGrid& g, cera::GridCell c) {
  return g.is_occupied(c) ? 'o' : g.is_free(c) ? 'f' : 'u';
}

}  // namespace

std::uint32_t trace_events(TraceLevel level) {
  switch (level) {
    case TraceLevel::none: return cranium::kTraceError;
    case TraceLevel::commands: return cranium::kTraceWin | cranium::kTraceCommand | cranium::kTraceError;
    case TraceLevel::standard: return cranium::kTraceAll & ~cranium::kTraceActivation;
    case TraceLevel::full: return cranium::kTraceAll;
  }
  return cranium::kTraceAll;
}

std::string_view trace_file_name(TraceFormat format) {
  return format == TraceFormat::jsonl ? tracing::kPlainTraceName : tracing::kCompressedTraceName;
}

std::optional<MapCells> map_cells(const cera::OccupancyGrid& g) {
  int lo_x = g.width(), lo_y = g.height(), hi_x = -1, hi_y = -1;
  for (int y = 0; y < g.height(); ++y) {
    for (int x = 0; x < g.width(); ++x) {
      if (g.is_unknown({x, y})) continue;
      lo_x = std::min(lo_x, x), hi_x = std::max(hi_x, x);
      lo_y = std::min(lo_y, y), hi_y = std::max(hi_y, y);
    }
  }
  if (hi_x < 0) return std::nullopt;
  MapCells m;
  m.resolution = g.resolution();
  m.origin_x = g.origin().x() + lo_x * g.resolution();
  m.origin_y = g.origin().y() + lo_y * g.resolution();
  m.width = hi_x - lo_x + 1;
  m.height = hi_y - lo_y + 1;
  char run_code = 0;
  std::size_t run = 0;
  const auto end_run = [&] {
    if (run > 0) m.runs += std::to_string(run) + run_code;
  };
  for (int y = lo_y; y <= hi_y; ++y) {
    for (int x = lo_x; x <= hi_x; ++x) {
      const char c = cell_code(g, {x, y});
      if (c != run_code) {
        end_run();
        run_code = c;
        run = 0;
      }
      ++run;
    }
  }
  end_run();
  return m;
}

// A trace that cannot even be created is an OutputError naming its final name, as every other
// output's.
EpisodeTrace::EpisodeTrace(const std::filesystem::path& dir, TraceLevel level, TraceFormat format,
                           const std::vector<Expectation>& expectations, bool summarize) try
    : dir_(dir),
      name_(trace_file_name(format)),
      episode_lines_(level == TraceLevel::standard || level == TraceLevel::full),
      posts_(expectations) {
  if (level == TraceLevel::none) return;  // error lines only, watched as written: no thread for them
  if (summarize) summary_ = std::make_unique<EpisodeSummary>(dir / name_);
  file_.emplace(temporary_path(dir / name_), name_, file_options(format, summary_.get()));
  formatter_ = std::thread([this] { queue_.run(); });
} catch (const std::runtime_error&) {
  throw OutputError((dir / trace_file_name(format)).string() + ": cannot write the file: " + std::strerror(errno));
}

// The writer names its temporary file; the user is told the final name.
void EpisodeTrace::write_failed(const std::string& what) {
  const std::string temporary = temporary_path(dir_ / name_).string();
  const std::string final_path = (dir_ / name_).string();
  std::string message = what.rfind(temporary, 0) == 0 ? final_path + what.substr(temporary.size()) : final_path + ": " + what;
  std::lock_guard lock(mutex_);
  if (!io_error_) io_error_ = std::move(message);
  failed_.store(true);
}

EpisodeTrace::~EpisodeTrace() { stop_formatting(); }

void EpisodeTrace::stop_formatting() {
  queue_.close();
  if (formatter_.joinable()) formatter_.join();
}

EpisodeSummary* EpisodeTrace::report_summary() {
  return committed_ && summary_ && summary_->ok() ? summary_.get() : nullptr;
}

std::optional<std::string> EpisodeTrace::io_error() const {
  {
    std::lock_guard lock(mutex_);
    if (io_error_) return io_error_;
  }
  // a line that could not be formatted (a payload's describe() threw): the trace is incomplete
  if (const std::optional<std::string> e = queue_.error()) {
    return (dir_ / name_).string() + ": a trace line could not be formatted: " + *e;
  }
  return std::nullopt;
}

void EpisodeTrace::write_line(std::string_view line) {
  // every line starts {"t":..,"ws":"..","ev":"..": look no further than the first few fields
  if (line.substr(0, 96).find("\"ev\":\"error\"") != std::string_view::npos) {
    std::lock_guard lock(mutex_);
    if (!error_) {
      const nlohmann::json j = nlohmann::json::parse(line, nullptr, false);
      if (j.is_object()) {
        error_ = j.value("proc", std::string("a processor")) + " in " + j.value("ws", std::string("?")) + ": " +
                 j.value("what", std::string("?"));
      } else {
        error_ = std::string(line);
      }
    }
  }
  queue_.write_line(line);
}

void EpisodeTrace::Lines::write_line(std::string_view line) {
  trace_.posts_.observe(line);
  if (!trace_.file_ || trace_.failed_.load()) return;
  try {
    trace_.file_->write_line(line);
  } catch (const std::exception& e) {  // the writer's thread could not write a frame
    trace_.write_failed(e.what());
  }
}

void EpisodeTrace::Lines::flush() {
  if (!trace_.file_ || trace_.failed_.load()) return;
  try {
    trace_.file_->flush();
  } catch (const std::exception& e) {
    trace_.write_failed(e.what());
  }
}

void EpisodeTrace::flush() {
  try {
    queue_.flush();
  } catch (const std::exception&) {  // a line could not be formatted: io_error() tells it
  }
}

void EpisodeTrace::commit(bool close) {
  stop_formatting();  // lines written from now on (a hung thread's) are dropped
  if (!file_) return;  // trace level none: an empty zstd file would not even decompress
  std::optional<tracing::TraceIndex> index;
  if (!failed()) {
    try {
      index = close ? file_->close() : file_->seal();
    } catch (const std::exception& e) {
      write_failed(e.what());
    }
  }
  const std::filesystem::path index_file = dir_ / tracing::kIndexName;
  if (index) {
    try {
      commit_file(dir_ / name_);
      write_file_atomically(index_file, tracing::to_json(*index));
      committed_ = true;
      return;
    } catch (const OutputError& e) {
      write_failed(e.what());
      std::error_code ignored;  // a trace without its index is not kept either
      std::filesystem::remove(dir_ / name_, ignored);
    }
  }
  discard_file(dir_ / name_);
  discard_file(index_file);
}

void EpisodeTrace::ground_truth(TimeMs t, const robots::Pose2D& pose) {
  if (!episode_lines_ || t < next_ground_truth_ms_) return;
  next_ground_truth_ms_ = (t / kGroundTruthPeriodMs + 1) * kGroundTruthPeriodMs;
  cranium::JsonWriter w;
  const double xyt[3] = {pose.x, pose.y, pose.theta};
  w.begin_object().field("t", t).field("ws", "episode").field("ev", "ground_truth");
  w.key("pose").values(xyt);
  w.end_object();
  write_line(w.str());
}

void EpisodeTrace::map(TimeMs t, const std::shared_ptr<const cera::OccupancyGrid>& grid) {
  if (!episode_lines_ || !grid || grid == last_map_ || t < next_map_ms_) return;
  last_map_ = grid;
  next_map_ms_ = (t / kMapPeriodMs + 1) * kMapPeriodMs;
  const std::optional<MapCells> m = map_cells(*grid);
  if (!m) return;
  cranium::JsonWriter w;
  const double origin[2] = {m->origin_x, m->origin_y};
  w.begin_object().field("t", t).field("ws", "episode").field("ev", "map");
  w.key("origin").values(origin);
  w.field("resolution", m->resolution).field("width", m->width).field("height", m->height).field("cells", m->runs);
  w.end_object();
  write_line(w.str());
}

std::optional<std::string> EpisodeTrace::first_processor_error() const {
  std::lock_guard lock(mutex_);
  return error_;
}

}  // namespace experiments::detail

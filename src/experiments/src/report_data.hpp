#pragma once
// What the episode report (report.html) shows, extracted from an episode folder: the settings,
// the metrics, coverage.csv and a summary of the trace sampled every 100 ms of simulated time,
// small enough to sit inside the page (the trace itself is hundreds of MB). Its JSON:
//
//   {"format":"cera-episode-report","version":1,"title":..,"video":"video.mp4"|null,"fps":30,
//    "scenario":[[path,value],..],"metrics":{metrics.json},"coverage":[[t_s,fraction],..],
//    "trace":null|{..}}
//
// "trace" (null without one: trace level none): times are ms of simulated time, ids compact: an
// id below 2^48 is the local part of an item of the workspace the record belongs to (its full id
// is that workspace's base, the top 16 bits, plus it), a larger one is a full id.
//   "end_ms", "period_ms" (100), "ticks" (end_ms / period_ms + 1),
//   "workspaces": {name: base id}, "strings": [..] (types, producers, reasons: by index),
//   "pose": [x, y, theta, ..] the believed pose (newest body_state at or before each tick),
//   "state_names": [..], "state": [[t, value per name], ..] (the core layer's state lines),
//   "attention": [[t, x, y, reason, kernel, scale], ..] (the model's context commands, with the
//                mission workspace's kernel), "params": [[t, ws, {field: value}], ..],
//   "context": [[t, ws], ..] (context command lines: marks),
//   "behaviors": [[t0, t1, layer, label, outcome], ..] (layer "simple" or "mission"),
//   "bumps": [[t, panel], ..] (presses), "reflexes": [[t, kind, priority], ..],
//   "signals": {"mismatch": [count per second], "novelty": [..]} (original posts, not copies),
//   "maps": [[t, origin_x, origin_y, resolution, width, height, runs], ..] (the episode's map lines),
//   "competitions": {ws: [record|null per tick]}: the competition nearest each tick (ties: the
//                earlier), [t, threshold, [winner..], [[type, n, [id, activation, ..]], ..],
//                [[jx, jy], ..]] (types by string index, activations to 4 significant digits
//                as `cera trace` prints them), null where no record is nearer this tick than the next's,
//   "explicit_content": "mission" (the workspace whose winners reach the core layer),
//   "kinds": [[type, producer], ..] (string indexes),
//   "items": {ws: {"id": [..], "t": [..], "kind": [..], "activation": [..], "sources": [..],
//                "from": [..], "content": {local id: [signal|null, [jx, jy]|null]}}}: every winner
//                shown and all of its sources, so that the page prints a provenance tree as
//                `cera trace --why` does, in id order column by column: "id" and "t" as
//                differences from the previous item's (the first from the workspace's base and
//                0), "kind" an index into "kinds", "activation" to 4 significant digits,
//                "sources" how many of "from" are the item's (in order): a number is an older item
//                of the same workspace that many ids below it, a string a full id; "content" the
//                signal and referent of the explicit content's winners. "items_complete" false if
//                the limit (kMaxReportItems) cut the walk short.
#include <cstddef>
#include <filesystem>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

namespace experiments::detail {

inline constexpr std::size_t kMaxReportItems = 200000;

// The trace summary above built from the lines as the episode writes them (frame() on the trace
// writer's thread, tracing::TraceFileOptions::on_frame), so that the report after the episode
// need not read the trace again: the same JSON as from the written trace. A line it cannot take
// (one the trace reader would refuse) makes it unusable (ok() false): the report then reads the
// trace, and says what is wrong with it, as before.
class EpisodeSummary {
 public:
  explicit EpisodeSummary(std::filesystem::path trace_file);  // the trace's final name, for errors
  ~EpisodeSummary();
  EpisodeSummary(const EpisodeSummary&) = delete;
  EpisodeSummary& operator=(const EpisodeSummary&) = delete;

  void frame(const std::string& lines) noexcept;  // one frame's lines, frames in file order
  bool ok() const;
  // The summary of every line taken (once the last frame is in). Throws tracing::TraceError.
  nlohmann::json finish();
  // Starts finish()'s work on a thread of its own once the last frame is in (no frame() after
  // this), for finish() to return: the episode's images are written meanwhile.
  void finish_in_background();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The value "%.4g" prints, read back (snprintf, then strtod): the report's activations, to 4
// significant digits. The same double for every input (negative zero stays negative; NaN and the
// infinities as strtod reads "nan", "-nan", "inf"), without text for finite values that are not
// within a hair of a rounding tie: a report rounds some 10^5 of them.
double significant4(double v);
// The same by snprintf and strtod: the definition, and what significant4 does near ties.
double significant4_by_text(double v);

// `metrics` is the episode's metrics.json text. Throws tracing::TraceError for a trace that is
// there but unreadable, std::invalid_argument naming the file for bad metrics or scenario.xml.
// With `summary` (ok(), of this episode's whole trace) the trace is not read.
nlohmann::json episode_report_data(const std::filesystem::path& dir, const std::string& metrics,
                                   EpisodeSummary* summary = nullptr);

// The resolved scenario.xml as [path, value] rows: "robot.sonar.max_range_m", and one row per
// event or expectation ("events.set", "at_s=20 path=... value=..."). Empty without the file.
nlohmann::json scenario_rows(const std::filesystem::path& scenario_xml);

}  // namespace experiments::detail

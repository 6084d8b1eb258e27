#pragma once
// report.html: a page that opens from the file system (no network, no server) and shows a run.
//
// An episode's report: its video with a timeline under it (coverage, the model's state, the
// attention target's distance and kernel, behaviors, bumps and reflexes, mismatch and novelty
// counts, context commands), synchronised both ways; at the cursor the robot's map with its path,
// each workspace's competition, the explicit content sent to the core layer and the model's
// output; a winner's provenance tree as `cera trace --why` prints it; a header with the settings,
// the status, the metrics and the expectations. Its data is a summary of the trace every 100 ms
// of simulated time (src/report_data.hpp), inside the page; the video stays beside it.
//
// A sweep's or comparison's report: the summary and aggregate tables (sortable, 95% CIs), the
// plots and a link to each episode's report; failed and interrupted episodes with their message.
#include <cstdint>
#include <filesystem>
#include <string>

namespace experiments {

struct ReportFile {
  std::filesystem::path path;   // DIR/report.html
  std::uintmax_t bytes = 0;
  std::uintmax_t data_bytes = 0;  // the data inside it
};

// Writes DIR/report.html (under a temporary name, renamed when complete) from the episode
// folder: metrics.json, scenario.xml, coverage.csv, the trace through its index, video.mp4 if
// there. `metrics` is metrics.json's text (an episode passes it before it writes the file).
// Throws tracing::TraceError for a trace that is there but unreadable (truncated, no index),
// std::invalid_argument naming the file for bad metrics.json or scenario.xml, and
// std::runtime_error naming the file if the page cannot be written.
ReportFile write_episode_report(const std::filesystem::path& dir, const std::string& metrics);
// The same, reading DIR/metrics.json (std::invalid_argument if it is missing: no finished episode).
ReportFile write_episode_report(const std::filesystem::path& dir);

// Rebuilds a sweep folder's report.html (and its summary files) from its sweep.xml and its
// episodes' folders, as `cera sweep --merge` does.
ReportFile write_sweep_report(const std::filesystem::path& dir);

}  // namespace experiments

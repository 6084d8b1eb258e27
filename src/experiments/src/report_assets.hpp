#pragma once
// The report pages' files (src/experiments/report/), compiled in by cmake/EmbedFiles.cmake.
#include <string_view>

namespace experiments::detail {

extern const std::string_view kEpisodePageHtml;    // report/episode.html
extern const std::string_view kEpisodePageScript;  // report/episode.js
extern const std::string_view kSweepPageHtml;      // report/sweep.html
extern const std::string_view kSweepPageScript;    // report/sweep.js
extern const std::string_view kReportStyle;        // report/report.css
extern const std::string_view kReportCommonScript; // report/common.js

}  // namespace experiments::detail

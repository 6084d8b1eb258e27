#include "episode_report.hpp"

#include <fstream>
#include <sstream>
#include <stdexcept>

#include "experiments/output_files.hpp"
#include "experiments/report.hpp"
#include "report_assets.hpp"
#include "report_data.hpp"
#include "report_page.hpp"

namespace experiments {

namespace {

ReportFile write_report(const std::filesystem::path& dir, const std::string& metrics, detail::EpisodeSummary* summary) {
  const nlohmann::json data = detail::episode_report_data(dir, metrics, summary);
  std::string title = data.at("title").get<std::string>();
  const nlohmann::json& m = data.at("metrics");
  if (m.contains("model") && m.contains("seed")) title += " (" + m.value("model", "") + ", seed " + m.at("seed").dump() + ")";
  const std::string json = detail::script_json(data);
  const std::string page = detail::report_page(detail::kEpisodePageHtml, detail::kEpisodePageScript, json, title);
  ReportFile file{dir / "report.html", page.size(), json.size()};
  write_file_atomically(file.path, page);
  return file;
}

}  // namespace

ReportFile write_episode_report(const std::filesystem::path& dir, const std::string& metrics) {
  return write_report(dir, metrics, nullptr);
}

ReportFile write_episode_report(const std::filesystem::path& dir) {
  const std::filesystem::path metrics = dir / "metrics.json";
  std::ifstream in(metrics, std::ios::binary);
  if (!in) {
    throw std::invalid_argument(metrics.string() + ": cannot open (expected a finished episode's folder: `cera run` writes metrics.json last)");
  }
  std::ostringstream text;
  text << in.rdbuf();
  return write_episode_report(dir, text.str());
}

namespace detail {

void write_report_of_episode(const std::filesystem::path& dir, EpisodeMetrics& m, EpisodeSummary* summary) {
  try {
    write_report(dir, to_json(m), summary);
  } catch (const std::exception& e) {
    m.warnings.push_back(std::string("report.html was not written: ") + e.what());
  }
}

}  // namespace detail

}  // namespace experiments

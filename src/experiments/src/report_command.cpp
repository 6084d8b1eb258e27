#include "report_command.hpp"

#include <cstdio>
#include <filesystem>

#include "experiments/report.hpp"
#include "experiments/scenario.hpp"
#include "tracing/trace_reader.hpp"

namespace experiments::detail {

namespace {

constexpr int kBadInput = 2;
constexpr int kFailed = 3;

const char* const kReportUsage = "usage: cera report DIR      DIR/report.html, for an episode or a sweep folder\n";

std::string megabytes(std::uintmax_t bytes) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f MB", static_cast<double>(bytes) / 1e6);
  return buf;
}

}  // namespace

int run_report_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  if (args.size() != 1 || args[0].starts_with("-")) {
    err << "cera: report: expected one episode or sweep folder" << (args.empty() || !args[0].starts_with("-") ? "" : " (no options)") << "\n"
        << kReportUsage;
    return kBadInput;
  }
  const std::filesystem::path dir = args[0];
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) {
    err << "cera: " << dir.string() << ": no such folder\n";
    return kBadInput;
  }
  const bool sweep = std::filesystem::exists(dir / "sweep.xml");
  if (!sweep && !std::filesystem::exists(dir / "metrics.json")) {
    err << "cera: " << (dir / "metrics.json").string()
        << ": no such file (expected a finished episode's folder, or a sweep folder with sweep.xml)\n";
    return kBadInput;
  }
  try {
    const ReportFile f = sweep ? write_sweep_report(dir) : write_episode_report(dir);
    out << f.path.string() << ": " << megabytes(f.bytes) << " (its data " << megabytes(f.data_bytes) << ")\n";
    return 0;
  } catch (const tracing::TraceError& e) {
    err << "cera: " << e.what() << "\n";
    return kBadInput;
  } catch (const ScenarioError& e) {
    err << e.what() << "\n";
    return kBadInput;
  } catch (const std::invalid_argument& e) {
    err << "cera: " << e.what() << "\n";
    return kBadInput;
  } catch (const std::exception& e) {
    err << "cera: " << e.what() << "\n";
    return kFailed;
  }
}

}  // namespace experiments::detail

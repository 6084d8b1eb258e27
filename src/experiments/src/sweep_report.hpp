#pragma once
// A sweep folder's report.html (experiments/report.hpp): its data and the page.
#include <filesystem>
#include <vector>

#include <nlohmann/json.hpp>

#include "experiments/report.hpp"
#include "sweep_summary.hpp"

namespace experiments::detail {

// {"format":"cera-sweep-report","version":1,"name","source","scenario","seeds","varied":[path..],
//  "fixed":[[path,value]..],"columns":[{"name","wall_clock"}..],
//  "episodes":[{"folder","values","seed","status","message","metrics":[value|null per column],
//               "report": the episode folder has report.html}..],
//  "conditions":[{"label","values","episodes","complete","metrics":[[n,mean,sd,ci_low,ci_high]..]}..],
//  "plots":[file names beside the page]}
nlohmann::json sweep_report_data(const SweepResults& results, const std::filesystem::path& dir,
                                 const std::vector<std::filesystem::path>& plots);

ReportFile write_sweep_report_file(const SweepResults& results, const std::filesystem::path& dir,
                                   const std::vector<std::filesystem::path>& plots);

}  // namespace experiments::detail

#pragma once
// The sweep folder's plots: coverage against time per condition (the mean, with its 95%
// confidence band) and final coverage against each varied parameter (one line per combination
// of the other varied parameters, with 95% confidence bars).
#include <filesystem>
#include <vector>

#include "sweep_summary.hpp"

namespace experiments::detail {

// Writes the plots into `dir`; returns their files. A plot with no data is not written.
std::vector<std::filesystem::path> write_sweep_plots(const SweepResults& results, const std::filesystem::path& dir);

}  // namespace experiments::detail

#pragma once
// Model comparison (the paper's comparative study): each cognitive model on the same scenario
// (world, agent, mission) and the same seeds. A comparison is a sweep over model.name, run by
// the sweep machinery into a sweep folder; its table is Markdown (compare.md in the folder).
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "experiments/sweep.hpp"

namespace experiments {

struct Comparison {
  std::filesystem::path scenario;               // the scenario file
  std::vector<std::string> models;              // in table order
  std::vector<std::uint64_t> seeds;
  std::vector<ParameterOverride> overrides;     // applied to every episode (--duration, --set ...)
};

// The sweep that runs the comparison. Throws ScenarioError for an unknown model or a bad
// override (named by its flag), or a comparison without models or seeds.
Sweep comparison_sweep(const Comparison& comparison);

// The Markdown table of a comparison's (or any sweep's) folder: one row per condition, one
// column per metric, each "mean [95% CI low, high]", and how many episodes are complete.
std::string comparison_table(const std::filesystem::path& sweep_dir);

}  // namespace experiments

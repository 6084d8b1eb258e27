#pragma once
// The files a sweep's episodes read (the base scenario, every world it or the sweep names, a
// floor plan's image, an MJCF's includes) and a hash of each one's content, kept in the sweep
// folder (inputs.json) from the sweep's start. A later run into that folder (--resume, another
// shard) whose files read differently would mix episodes of two experiments in one condition:
// it is refused before any episode starts.
#include <filesystem>
#include <map>
#include <string>

#include "experiments/sweep.hpp"

namespace experiments::detail {

inline constexpr const char* kInputsFile = "inputs.json";

// Path -> "fnv1a64:<16 hex digits>" of every input file of `sweep`.
std::map<std::string, std::string> sweep_input_hashes(const Sweep& sweep);

// Writes dir/inputs.json if the folder has none; else checks that every file it lists still
// reads the same. Throws ScenarioError naming the first file that changed (or went).
void check_sweep_inputs(const Sweep& sweep, const std::filesystem::path& dir);

}  // namespace experiments::detail

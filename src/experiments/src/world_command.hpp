#pragma once
// `cera world generate OUT.yaml [--width-m W] [--height-m H] [--seed N] [--speckle P]`: a
// seeded building as a ROS map_server floor plan (OUT.yaml and OUT.png) that <world map=...>
// loads. Exit codes: 0 written, 2 bad input (one line, nothing written), 3 the files could not
// be written.
#include <ostream>
#include <string>
#include <vector>

namespace experiments::detail {

// `args` from the command on: {"world", "generate", ...}.
int run_world_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

inline constexpr const char* kWorldUsage =
    "cera world generate OUT.yaml [--width-m W] [--height-m H] [--seed N] [--speckle P]";

}  // namespace experiments::detail

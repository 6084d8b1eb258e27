// Sweep files: experiments::parse_sweep on arbitrary text (relative paths against the built-in
// scenarios' folder, the base scenario loaded and every value checked against it), then the
// grid expanded and the sweep written out and read back. Bad input must end in a ScenarioError
// "fuzz-sweep.xml[:LINE]: ..." on one line; a grid too large is refused, never allocated.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "experiments/scenario.hpp"
#include "experiments/sweep.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::filesystem::path base = experiments::builtin_scenarios_dir();
  const std::string_view xml(reinterpret_cast<const char*>(data), size);
  try {
    const experiments::Sweep sweep = experiments::parse_sweep(xml, "fuzz-sweep.xml", base);
    const std::size_t count = experiments::episode_count(sweep);
    if (count > experiments::kMaxSweepEpisodes) {
      cera_fuzz::finding("a sweep of " + std::to_string(count) + " episodes was accepted");
    }
    if (experiments::expand_grid(sweep).size() != count) cera_fuzz::finding("expand_grid disagrees with episode_count");
    experiments::parse_sweep(experiments::to_xml(sweep), "fuzz-sweep-resolved.xml", base);
  } catch (const experiments::ScenarioError& e) {
    cera_fuzz::check_error_message(e.what(), "fuzz-sweep");
  } catch (const std::exception& e) {
    cera_fuzz::finding(std::string("not a ScenarioError: ") + e.what());
  }
  return 0;
}

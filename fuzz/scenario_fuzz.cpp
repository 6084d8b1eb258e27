// Scenario files: experiments::parse_scenario on arbitrary text, resolving relative paths
// against the built-in scenarios' folder (so "../models/mjcf/worlds/office.xml" exists).
// Bad input must end in a ScenarioError "fuzz.xml[:LINE]: ..." on one line.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "experiments/scenario.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::filesystem::path base = experiments::builtin_scenarios_dir();
  const std::string_view xml(reinterpret_cast<const char*>(data), size);
  try {
    const experiments::Scenario scenario = experiments::parse_scenario(xml, "fuzz.xml", base);
    // a scenario that parsed must also write out and read back (the resolved scenario.xml)
    experiments::parse_scenario(experiments::to_xml(scenario), "fuzz-resolved.xml", base);
  } catch (const experiments::ScenarioError& e) {
    cera_fuzz::check_error_message(e.what(), "fuzz");
  } catch (const std::exception& e) {
    cera_fuzz::finding(std::string("not a ScenarioError: ") + e.what());
  }
  return 0;
}

// Floor plans: robots' map loader on a map.yaml and the image it names. The input is the YAML
// text, a NUL byte, then the bytes of map.pgm (the seeds' YAML names "map.pgm"; the fuzzer may
// name another file). Bad input must end in a std::runtime_error "<scratch>/map.yaml[:LINE]: ..."
// on one line, never a crash, a hang or a huge allocation.
//
// By default each input goes through read_occupancy_map and map_world_mjcf (the YAML, the image
// and the conversion to walls: all the code that reads the untrusted bytes). With
// CERA_FUZZ_MAP_WORLD=1 it goes through World::from_map_yaml instead, which also compiles the
// MJCF with MuJoCo and finds the default start: measured here at about 0.5 inputs a second
// (ASan, loaded 2-core machine), too slow to fuzz by default.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "fuzz_support.hpp"
#include "robots/map_world.hpp"
#include "robots/world.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const cera_fuzz::ScratchDir scratch;
  static const bool whole_world = std::getenv("CERA_FUZZ_MAP_WORLD") != nullptr;
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  const std::size_t split = input.find('\0');
  const std::string_view yaml = input.substr(0, split);
  const std::string_view image = split == std::string_view::npos ? std::string_view() : input.substr(split + 1);
  const std::filesystem::path yaml_path = scratch.write("map.yaml", yaml);
  scratch.write("map.pgm", image);
  try {
    if (whole_world) {
      const robots::World world = robots::World::from_map_yaml(yaml_path);
    } else {
      const robots::OccupancyMap map = robots::read_occupancy_map(yaml_path);
      const std::string mjcf = robots::map_world_mjcf(map, {.models_dir = "/models"});
      if (mjcf.find("</mujoco>") == std::string::npos) cera_fuzz::finding("map_world_mjcf wrote no whole document");
    }
  } catch (const std::runtime_error& e) {
    cera_fuzz::check_error_message(e.what(), yaml_path.string());
  } catch (const std::exception& e) {
    cera_fuzz::finding(std::string("not a std::runtime_error: ") + e.what());
  }
  return 0;
}

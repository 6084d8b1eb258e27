#include "world_command.hpp"

#include <cmath>
#include <filesystem>
#include <optional>
#include <stdexcept>

#include "building_settings.hpp"
#include "robots/building_generator.hpp"
#include "scenario_values.hpp"

namespace experiments::detail {
namespace {

struct WorldArguments {
  std::filesystem::path out;
  robots::BuildingSpec spec;
};

// Throws std::invalid_argument with the one-line message.
WorldArguments parse(const std::vector<std::string>& args) {
  if (args.size() < 2) throw std::invalid_argument("world: expected a subcommand (generate)");
  if (args[1] != "generate") throw std::invalid_argument("world: unknown subcommand '" + args[1] + "' (expected generate)");
  WorldArguments w;
  std::optional<std::filesystem::path> out;
  for (std::size_t i = 2; i < args.size(); ++i) {
    std::string flag = args[i];
    std::optional<std::string> value;
    if (flag.starts_with("--") && flag.find('=') != std::string::npos) {
      value = flag.substr(flag.find('=') + 1);
      flag = flag.substr(0, flag.find('='));
    }
    if (!flag.starts_with("-")) {
      if (out) throw std::invalid_argument("world generate: more than one output given ('" + out->string() + "', '" + flag + "')");
      out = flag;
      continue;
    }
    const BuildingSetting* setting = nullptr;
    for (const BuildingSetting& s : building_settings()) {
      if (s.flag == flag) setting = &s;
    }
    if (!setting) throw std::invalid_argument("world generate: unknown option '" + flag + "'");
    if (!value) {
      if (i + 1 >= args.size()) throw std::invalid_argument(flag + ": expected a value");
      value = args[++i];
    }
    try {
      setting->set(w.spec, *value);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(flag + ": " + e.what());
    }
  }
  if (!out) throw std::invalid_argument("world generate: expected the output file OUT.yaml");
  if (out->extension() != ".yaml" || out->stem().empty()) {
    throw std::invalid_argument("world generate: " + out->string() + ": expected a file name ending in .yaml");
  }
  if (std::filesystem::is_directory(*out)) throw std::invalid_argument("world generate: " + out->string() + " is a folder");
  w.out = *out;
  return w;
}

std::string count(std::size_t n, const char* one, const char* many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

}  // namespace

int run_world_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  WorldArguments w;
  robots::BuildingPlan plan;
  try {
    w = parse(args);
    plan = robots::generate_building(w.spec);
  } catch (const std::invalid_argument& e) {
    err << "cera: " << e.what() << " (usage: " << kWorldUsage << ")\n";
    return 2;
  } catch (const std::exception& e) {
    err << "cera: world generate: " << e.what() << "\n";
    return 3;
  }
  try {
    robots::write_building(plan, w.spec, w.out);
  } catch (const std::invalid_argument& e) {
    err << "cera: world generate: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    err << "cera: world generate: " << e.what() << "\n";
    return 3;
  }
  std::filesystem::path image = w.out;
  image.replace_extension(".png");
  out << w.out.string() << ", " << image.filename().string() << ": " << format_number(w.spec.width_m) << " m x "
      << format_number(w.spec.height_m) << " m, seed " << w.spec.seed << ", speckle " << format_number(w.spec.speckle)
      << ": " << count(plan.corridors.size(), "corridor", "corridors") << ", " << count(plan.rooms.size(), "room", "rooms")
      << ", " << count(plan.doorways.size(), "doorway", "doorways") << ", "
      << count(plan.furniture.size(), "piece of furniture", "pieces of furniture") << "\n";
  return 0;
}

}  // namespace experiments::detail

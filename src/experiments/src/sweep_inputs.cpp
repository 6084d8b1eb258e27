#include "sweep_inputs.hpp"

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <set>

#include <nlohmann/json.hpp>
#include <tinyxml2.h>

#include "experiments/output_files.hpp"
#include "robots/map_world.hpp"
#include "robots/input_file.hpp"

namespace experiments::detail {

namespace {

// FNV-1a over the file's bytes: a change detector for files the user edits, not a defence
// against anyone forging a file.
std::string content_hash(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return "unreadable";
  std::uint64_t hash = 14695981039346656037ull;
  char buffer[65536];
  while (in.read(buffer, sizeof buffer) || in.gcount() > 0) {
    for (std::streamsize i = 0; i < in.gcount(); ++i) hash = (hash ^ static_cast<unsigned char>(buffer[i])) * 1099511628211ull;
  }
  char text[32];
  std::snprintf(text, sizeof text, "fnv1a64:%016llx", static_cast<unsigned long long>(hash));
  return text;
}

// An MJCF file and what it includes (MuJoCo resolves includes against the top file's folder).
void add_mjcf(const std::filesystem::path& file, const std::filesystem::path& top_dir, std::set<std::filesystem::path>& out,
              int depth = 0) {
  if (!out.insert(file).second || depth > 16) return;
  tinyxml2::XMLDocument doc;
  if (doc.LoadFile(file.c_str()) != tinyxml2::XML_SUCCESS) return;  // hashed as it is all the same
  std::vector<const tinyxml2::XMLElement*> todo{doc.RootElement()};
  while (!todo.empty()) {
    const tinyxml2::XMLElement* e = todo.back();
    todo.pop_back();
    if (!e) continue;
    if (std::string_view(e->Name()) == "include" && e->Attribute("file")) {
      add_mjcf((top_dir / e->Attribute("file")).lexically_normal(), top_dir, out, depth + 1);
    }
    for (const tinyxml2::XMLElement* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) todo.push_back(c);
  }
}

void add_world(WorldFormat format, const std::filesystem::path& file, std::set<std::filesystem::path>& out) {
  if (file.empty()) return;
  if (format == WorldFormat::mjcf) return add_mjcf(file, file.parent_path(), out);
  out.insert(file);
  try {
    out.insert(robots::read_occupancy_map(file).image_path);
  } catch (const std::exception&) {
    // the episodes will say what is wrong with it; its YAML is hashed all the same
  }
}

}  // namespace

std::map<std::string, std::string> sweep_input_hashes(const Sweep& sweep) {
  std::set<std::filesystem::path> files{sweep.scenario};
  Scenario base = load_scenario(sweep.scenario);
  for (const ParameterOverride& o : sweep.fixed) set_parameter(base, o.path, o.value, o.origin, sweep.scenario.parent_path());
  add_world(base.world_format, base.world_file, files);
  for (const SweepParameter& p : sweep.varied) {
    if (!p.path.starts_with("world.")) continue;
    for (const std::string& v : p.values) {
      Scenario s = base;
      set_parameter(s, p.path, v, p.origin, sweep.scenario.parent_path());
      add_world(s.world_format, s.world_file, files);
    }
  }
  std::map<std::string, std::string> hashes;
  for (const std::filesystem::path& f : files) hashes[f.string()] = content_hash(f);
  return hashes;
}

void check_sweep_inputs(const Sweep& sweep, const std::filesystem::path& dir) {
  const std::filesystem::path file = dir / kInputsFile;
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    nlohmann::json j;
    j["what"] = "the files this sweep's episodes read, hashed when it started; a run whose files differ is refused";
    j["files"] = sweep_input_hashes(sweep);
    // shards starting at once each write their own temporary file; the contents agree
    const std::filesystem::path own = dir / ("inputs." + std::to_string(getpid()) + ".json");
    write_file_atomically(own, j.dump(2) + "\n");
    std::error_code ec;
    std::filesystem::rename(own, file, ec);
    if (ec) throw OutputError(file.string() + ": cannot write the file: " + ec.message());
    return;
  }
  const nlohmann::json recorded = nlohmann::json::parse(in, nullptr, false);
  if (recorded.is_discarded() || !recorded.contains("files") || !recorded["files"].is_object()) {
    throw ScenarioError(file.string() + ": not the inputs record of a sweep (expected {\"files\": {PATH: HASH}}; "
                                        "remove it to start the record afresh)");
  }
  for (const auto& [path, hash] : recorded["files"].items()) {
    if (!hash.is_string() || content_hash(path) != hash.get<std::string>()) {
      throw ScenarioError(path + ": changed since the sweep in " + dir.string() +
                          " started (its episodes so far read another version of it); restore the file, or run the "
                          "changed sweep into a new --out");
    }
  }
}

}  // namespace experiments::detail

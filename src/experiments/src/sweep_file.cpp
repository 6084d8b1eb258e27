// Sweep files: XML -> Sweep, and back (the sweep folder's sweep.xml). Every error names the file,
// the line and what was expected; varied and fixed values are checked against the base scenario
// here, so that a bad value stops the sweep before any episode runs.
#include <algorithm>
#include <cctype>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <tinyxml2.h>

#include "experiments/sweep.hpp"
#include "episode_setup.hpp"
#include "robots/input_file.hpp"
#include "scenario_parameters.hpp"
#include "scenario_values.hpp"

namespace experiments {

namespace {

// The values list of a <vary>: separated by commas (a value may hold spaces: "0 3").
std::vector<std::string> split_values(std::string_view text) {
  std::vector<std::string> values;
  std::size_t begin = 0;
  while (begin <= text.size()) {
    const std::size_t comma = std::min(text.find(',', begin), text.size());
    std::string_view v = text.substr(begin, comma - begin);
    while (!v.empty() && std::isspace(static_cast<unsigned char>(v.front()))) v.remove_prefix(1);
    while (!v.empty() && std::isspace(static_cast<unsigned char>(v.back()))) v.remove_suffix(1);
    values.emplace_back(v);
    begin = comma + 1;
  }
  return values;
}

// World files given relative to the sweep file are made absolute: the episodes' processes
// resolve --set values against their own working folder.
std::string resolved_value(const std::string& path, const std::string& value, const std::filesystem::path& base_dir) {
  const bool file = path == "world.mjcf" || path == "world.map";
  if (!file || value.empty() || std::filesystem::path(value).is_absolute()) return value;
  return (base_dir / value).lexically_normal().string();
}

class SweepReader {
 public:
  SweepReader(const std::string& source, const std::filesystem::path& base_dir, bool check_scenario)
      : source_(source), base_dir_(base_dir), check_scenario_(check_scenario) {}

  Sweep read(const tinyxml2::XMLDocument& doc) {
    const tinyxml2::XMLElement* root = doc.RootElement();
    if (!root) fail(1, "expected a <sweep> element, found none");
    if (std::string_view(root->Name()) != "sweep") {
      fail(root->GetLineNum(), "expected the root element <sweep>, got <" + std::string(root->Name()) + ">");
    }
    sweep_.source = source_;
    check_attributes(*root, {"name"});
    if (const char* name = root->Attribute("name")) {
      if (std::string_view(name).empty()) fail(root->GetLineNum(), "<sweep name> must not be empty");
      sweep_.name = name;
    } else {
      sweep_.name = std::filesystem::path(source_).stem().string();
    }
    int scenario_line = 0;
    int seeds_line = 0;
    for (const tinyxml2::XMLElement* e = root->FirstChildElement(); e; e = e->NextSiblingElement()) {
      const std::string name = e->Name();
      const int line = e->GetLineNum();
      if (e->FirstChildElement()) fail(line, "<" + name + "> has no child elements");
      if (name == "scenario") {
        once(scenario_line, line, name);
        check_attributes(*e, {"file"});
        sweep_.scenario = std::filesystem::absolute(base_dir_ / required(*e, "file")).lexically_normal();
        if (check_scenario_) {
          try {
            detail::existing_file(sweep_.scenario);
          } catch (const std::invalid_argument& error) {
            fail(line, std::string("scenario file: ") + error.what());
          }
        }
      } else if (name == "seeds") {
        once(seeds_line, line, name);
        check_attributes(*e, {"values"});
        try {
          sweep_.seeds = parse_seed_list(required(*e, "values"));
        } catch (const std::invalid_argument& error) {
          fail(line, std::string("<seeds values>: ") + error.what());
        }
      } else if (name == "set") {
        check_attributes(*e, {"path", "value"});
        const std::string path = parameter_path(*e);
        sweep_.fixed.push_back({path, resolved_value(path, required(*e, "value"), base_dir_), at(line)});
      } else if (name == "vary") {
        check_attributes(*e, {"path", "values"});
        read_vary(*e);
      } else {
        fail(line, "unknown element <" + name + "> in <sweep> (expected one of: scenario, seeds, set, vary)");
      }
    }
    if (!scenario_line) fail(root->GetLineNum(), "<sweep> needs a <scenario file=\"...\"/> element");
    if (!seeds_line) fail(root->GetLineNum(), "<sweep> needs a <seeds values=\"...\"/> element");
    if (episode_count(sweep_) > kMaxSweepEpisodes) {
      fail(root->GetLineNum(), "the sweep has " + count_text() + " episodes, more than the " +
                                   std::to_string(kMaxSweepEpisodes) + " allowed (fewer values or seeds?)");
    }
    if (check_scenario_) check_values();
    return sweep_;
  }

 private:
  [[noreturn]] void fail(int line, const std::string& what) const { throw ScenarioError(at(line) + ": " + what); }
  std::string at(int line) const { return source_ + ":" + std::to_string(line); }

  void once(int& seen_line, int line, const std::string& name) const {
    if (seen_line) fail(line, "duplicate element <" + name + "> (first given at " + at(seen_line) + ")");
    seen_line = line;
  }

  void check_attributes(const tinyxml2::XMLElement& e, std::initializer_list<std::string_view> allowed) const {
    for (const tinyxml2::XMLAttribute* a = e.FirstAttribute(); a; a = a->Next()) {
      if (std::find(allowed.begin(), allowed.end(), a->Name()) != allowed.end()) continue;
      std::string expected;
      for (std::string_view name : allowed) expected += (expected.empty() ? "" : ", ") + std::string(name);
      fail(a->GetLineNum(), "unknown attribute '" + std::string(a->Name()) + "' of <" + e.Name() + "> (expected " +
                                expected + ")");
    }
  }

  std::string required(const tinyxml2::XMLElement& e, const char* attribute) const {
    const char* v = e.Attribute(attribute);
    if (!v) fail(e.GetLineNum(), "<" + std::string(e.Name()) + "> needs the attribute '" + attribute + "'");
    return v;
  }

  std::string parameter_path(const tinyxml2::XMLElement& e) const {
    const std::string path = required(e, "path");
    if (path == "run.seed") fail(e.GetLineNum(), "run.seed is not set by <" + std::string(e.Name()) + ">: list the seeds in <seeds>");
    const std::vector<std::string> known = parameter_paths();
    const bool is_known = std::find(known.begin(), known.end(), path) != known.end() || path.starts_with("model.params.");
    if (!is_known) fail(e.GetLineNum(), "unknown parameter path '" + path + "' (see `cera help` for the paths)");
    return path;
  }

  void read_vary(const tinyxml2::XMLElement& e) {
    const int line = e.GetLineNum();
    SweepParameter p{parameter_path(e), {}, at(line)};
    for (const SweepParameter& other : sweep_.varied) {
      if (other.path == p.path) fail(line, "parameter " + p.path + " is varied twice (first at " + other.origin + ")");
    }
    std::set<std::string> seen;
    for (const std::string& v : split_values(required(e, "values"))) {
      if (v.empty()) fail(line, "<vary values>: expected values separated by commas, got an empty one");
      if (!seen.insert(v).second) fail(line, "<vary values>: the value '" + v + "' is listed twice");
      p.values.push_back(resolved_value(p.path, v, base_dir_));
    }
    sweep_.varied.push_back(std::move(p));
  }

  std::string count_text() const {
    std::size_t n = sweep_.seeds.size();
    std::string text = std::to_string(n);
    for (const SweepParameter& p : sweep_.varied) text += " x " + std::to_string(p.values.size());
    return text;
  }

  // Every fixed value, and each varied value on its own, set on the base scenario; no two values
  // of one <vary> the same once read ("0" and "0.0"); and the model of every condition built with
  // every model parameter the sweep gives it (so a parameter only one of the varied models has
  // stops the sweep here, not its episodes).
  void check_values() const {
    const Scenario base = load_scenario(sweep_.scenario);
    Scenario fixed = base;
    for (const ParameterOverride& o : sweep_.fixed) set_parameter(fixed, o.path, o.value, o.origin, base_dir_);
    for (const SweepParameter& p : sweep_.varied) {
      std::map<std::string, std::string> read;  // the value as the scenario holds it -> as written
      for (const std::string& v : p.values) {
        Scenario s = fixed;
        set_parameter(s, p.path, v, p.origin, base_dir_);
        const auto [it, fresh] = read.emplace(value_read(s, p.path), v);
        if (!fresh) {
          throw ScenarioError(p.origin + ": <vary values>: '" + it->second + "' and '" + v +
                              "' are the same value of " + p.path + " (one condition, listed twice)");
        }
      }
    }
    check_models(fixed);
  }

  // A parameter's value as the scenario holds it, written back (the resolved scenario's text).
  static std::string value_read(const Scenario& s, const std::string& path) {
    const std::string params = "model.params.";
    if (path.starts_with(params)) return detail::format_number(s.model_params.at(path.substr(params.size())));
    const detail::Parameter* p = detail::find_parameter(path);
    return p ? p->get(s).value_or("") : "";
  }

  // Every combination of the varied model settings (model.name, model.params.*), built.
  void check_models(const Scenario& fixed) const {
    std::vector<const SweepParameter*> model_settings;
    std::size_t combinations = 1;
    for (const SweepParameter& p : sweep_.varied) {
      if (!p.path.starts_with("model.")) continue;
      model_settings.push_back(&p);
      combinations = std::min<std::size_t>(combinations * p.values.size(), kMaxModelChecks + 1);
    }
    if (combinations > kMaxModelChecks) return;  // each value was checked on its own above
    for (std::size_t c = 0; c < combinations; ++c) {
      Scenario s = fixed;
      std::size_t rest = c;
      for (const SweepParameter* p : model_settings) {
        set_parameter(s, p->path, p->values[rest % p->values.size()], p->origin, base_dir_);
        rest /= p->values.size();
      }
      detail::check_model(s, cera::ModelRegistry::builtin());
    }
  }
  static constexpr std::size_t kMaxModelChecks = 10000;

  std::string source_;
  std::filesystem::path base_dir_;
  bool check_scenario_;
  Sweep sweep_;
};

}  // namespace

std::vector<std::uint64_t> parse_seed_list(std::string_view text) {
  std::vector<std::uint64_t> seeds;
  std::set<std::uint64_t> seen;
  const auto add = [&](std::uint64_t seed) {
    if (!seen.insert(seed).second) throw std::invalid_argument("the seed " + std::to_string(seed) + " is listed twice");
    if (seeds.size() >= kMaxSweepEpisodes) throw std::invalid_argument("more than " + std::to_string(kMaxSweepEpisodes) + " seeds");
    seeds.push_back(seed);
  };
  for (const std::string& item : split_values(text)) {
    if (item.empty()) throw std::invalid_argument("expected seeds such as '1-10' or '1, 3, 5-7', got '" + std::string(text) + "'");
    const std::size_t dash = item.find('-', 1);
    try {
      if (dash == std::string::npos) {
        add(detail::parse_unsigned(item));
        continue;
      }
      const std::uint64_t first = detail::parse_unsigned(item.substr(0, dash));
      const std::uint64_t last = detail::parse_unsigned(item.substr(dash + 1));
      if (last < first) throw std::invalid_argument("the range '" + item + "' goes down");
      for (std::uint64_t s = first;; ++s) {
        add(s);
        if (s == last) break;
      }
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("'" + item + "': " + e.what());
    }
  }
  return seeds;
}

Sweep parse_sweep(std::string_view xml, const std::string& source, const std::filesystem::path& base_dir,
                  bool check_scenario) {
  tinyxml2::XMLDocument doc;
  if (doc.Parse(xml.data(), xml.size()) != tinyxml2::XML_SUCCESS) {
    throw ScenarioError(source + ":" + std::to_string(doc.ErrorLineNum()) + ": malformed XML (" + doc.ErrorStr() + ")");
  }
  return SweepReader(source, std::filesystem::absolute(base_dir), check_scenario).read(doc);
}

Sweep load_sweep(const std::filesystem::path& file) {
  std::string text;
  try {
    text = robots::read_input_file(file, robots::kMaxTextInputBytes);
  } catch (const std::invalid_argument& e) {
    throw ScenarioError(file.string() + ": " + e.what() + " (expected a sweep file)");
  }
  return parse_sweep(text, file.string(), std::filesystem::absolute(file).parent_path());
}

std::string to_xml(const Sweep& sweep) {
  std::string seeds;
  for (std::uint64_t s : sweep.seeds) seeds += (seeds.empty() ? "" : ", ") + std::to_string(s);
  std::string out = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<!-- the sweep run in this folder (cera sweep --merge reads it) -->\n";
  out += "<sweep name=\"" + detail::xml_escaped(sweep.name) + "\">\n";
  out += "  <scenario file=\"" + detail::xml_escaped(sweep.scenario.string()) + "\"/>\n";
  out += "  <seeds values=\"" + seeds + "\"/>\n";
  for (const ParameterOverride& o : sweep.fixed) {
    out += "  <set path=\"" + detail::xml_escaped(o.path) + "\" value=\"" + detail::xml_escaped(o.value) + "\"/>\n";
  }
  for (const SweepParameter& p : sweep.varied) {
    std::string values;
    for (const std::string& v : p.values) values += (values.empty() ? "" : ", ") + v;
    out += "  <vary path=\"" + detail::xml_escaped(p.path) + "\" values=\"" + detail::xml_escaped(values) + "\"/>\n";
  }
  return out + "</sweep>\n";
}

}  // namespace experiments

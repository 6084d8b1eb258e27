// Scenario files: XML -> Scenario, through the parameter table. Every error names the file,
// the line of the element or attribute at fault and what was expected.
#include <algorithm>

#include <tinyxml2.h>

#include "experiments/scenario.hpp"
#include "robots/input_file.hpp"
#include "scenario_lists.hpp"
#include "scenario_parameters.hpp"

namespace experiments {

namespace {

using detail::Parameter;
using detail::SetContext;

std::string joined(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

class Reader {
 public:
  Reader(const std::string& source, const SetContext& ctx, Scenario& scenario)
      : source_(source), ctx_(ctx), s_(scenario) {}

  void read(const tinyxml2::XMLDocument& doc) {
    const tinyxml2::XMLElement* root = doc.RootElement();
    if (!root) fail(1, "expected a <scenario> element, found none");
    if (std::string_view(root->Name()) != detail::kRootElement) {
      fail(root->GetLineNum(), "expected the root element <scenario>, got <" + std::string(root->Name()) + ">");
    }
    s_.origins[std::string(detail::kRootElement)] = at(root->GetLineNum());
    read_element(*root, std::string(detail::kRootElement));
    if (!s_.origins.contains("world")) fail(root->GetLineNum(), "<scenario> needs a <world> element");
  }

 private:
  [[noreturn]] void fail(int line, const std::string& what) const { throw ScenarioError(at(line) + ": " + what); }
  std::string at(int line) const { return source_ + ":" + std::to_string(line); }

  // `path` is the element's path ("scenario" for the root, "noise.sonar").
  void read_element(const tinyxml2::XMLElement& e, const std::string& path) {
    const bool root = path == detail::kRootElement;
    for (const tinyxml2::XMLNode* n = e.FirstChild(); n; n = n->NextSibling()) {
      if (n->ToText()) fail(n->GetLineNum(), "unexpected text in <" + std::string(e.Name()) + "> (settings are attributes)");
    }
    for (const tinyxml2::XMLAttribute* a = e.FirstAttribute(); a; a = a->Next()) read_attribute(*a, e, path);
    check_required(e, path);
    // <generate/> alone is a building of the default spec
    if (path == "world.generate") s_.world_format = WorldFormat::generated;

    for (const tinyxml2::XMLElement* c = e.FirstChildElement(); c; c = c->NextSiblingElement()) {
      const std::string name = c->Name();
      const std::string child_path = root ? name : path + "." + name;
      std::vector<std::string> allowed = detail::child_elements(root ? "" : path);
      if (root) {
        allowed.push_back(detail::event_schema().container);
        allowed.push_back(detail::expectation_schema().container);
      }
      if (std::find(allowed.begin(), allowed.end(), name) == allowed.end()) {
        fail(c->GetLineNum(), "unknown element <" + name + "> in <" + std::string(e.Name()) + ">" +
                                  (allowed.empty() ? " (it has no child elements)"
                                                   : " (expected one of: " + joined(allowed) + ")"));
      }
      if (const auto it = s_.origins.find(child_path); it != s_.origins.end()) {
        fail(c->GetLineNum(), "duplicate element <" + name + "> (first given at " + it->second + ")");
      }
      s_.origins[child_path] = at(c->GetLineNum());
      if (root && name == detail::event_schema().container) {
        read_list(*c, detail::event_schema(), s_.events);
      } else if (root && name == detail::expectation_schema().container) {
        read_list(*c, detail::expectation_schema(), s_.expectations);
      } else {
        read_element(*c, child_path);
      }
    }
  }

  // <events> or <expectations>: items whose element names their kind, in file order.
  template <class Item>
  void read_list(const tinyxml2::XMLElement& list, const detail::ListSchema<Item>& schema, std::vector<Item>& out) {
    if (const tinyxml2::XMLAttribute* a = list.FirstAttribute()) {
      fail(a->GetLineNum(), "unknown attribute '" + std::string(a->Name()) + "' of <" + schema.container + "> (it has none)");
    }
    for (const tinyxml2::XMLNode* n = list.FirstChild(); n; n = n->NextSibling()) {
      if (n->ToText()) fail(n->GetLineNum(), "unexpected text in <" + schema.container + "> (settings are attributes)");
      const tinyxml2::XMLElement* c = n->ToElement();
      if (!c) continue;
      const std::string name = c->Name();
      const detail::ListElement<Item>* element = schema.find(name);
      if (!element) {
        fail(c->GetLineNum(),
             "unknown element <" + name + "> in <" + schema.container + "> (expected one of: " + schema.names() + ")");
      }
      if (c->FirstChild()) fail(c->GetLineNum(), "<" + name + "> takes attributes only, no content");
      Item item;
      element->start(item);
      item.origin = at(c->GetLineNum());
      std::vector<std::string> given;
      for (const tinyxml2::XMLAttribute* a = c->FirstAttribute(); a; a = a->Next()) {
        const std::string attribute = a->Name();
        const auto it = std::find_if(element->attributes.begin(), element->attributes.end(),
                                     [&](const auto& x) { return x.name == attribute; });
        if (it == element->attributes.end()) {
          std::vector<std::string> names;
          for (const auto& x : element->attributes) names.push_back(x.name);
          fail(a->GetLineNum(), "unknown attribute '" + attribute + "' of <" + name + "> (expected one of: " + joined(names) + ")");
        }
        try {
          it->set(item, a->Value());
        } catch (const std::invalid_argument& error) {
          fail(a->GetLineNum(), schema.container + "." + name + "." + attribute + ": " + error.what());
        }
        given.push_back(attribute);
      }
      for (const auto& x : element->attributes) {
        if (x.required && std::find(given.begin(), given.end(), x.name) == given.end()) {
          fail(c->GetLineNum(), "<" + name + "> needs attribute '" + x.name + "'");
        }
      }
      if (element->check) {
        try {
          element->check(item, ctx_);
        } catch (const std::invalid_argument& error) {
          fail(c->GetLineNum(), schema.container + "." + name + ": " + error.what());
        }
      }
      out.push_back(std::move(item));
    }
  }

  void read_attribute(const tinyxml2::XMLAttribute& a, const tinyxml2::XMLElement& e, const std::string& path) {
    const std::string name = a.Name();
    const std::string full = path + "." + name;
    try {
      if (path == detail::kModelParamsElement) {
        detail::set_model_param(s_, name, a.Value());
      } else if (const Parameter* p = detail::find_parameter(full)) {
        p->set(s_, a.Value(), ctx_);
      } else {
        const std::vector<std::string> allowed = detail::attributes_of(path);
        fail(a.GetLineNum(), "unknown attribute '" + name + "' of <" + std::string(e.Name()) + ">" +
                                 (allowed.empty() ? " (it has none)" : " (expected one of: " + joined(allowed) + ")"));
      }
    } catch (const std::invalid_argument& error) {
      fail(a.GetLineNum(), full + ": " + error.what());
    }
    s_.origins[full] = at(a.GetLineNum());
  }

  // The few attributes that must be given when their element is.
  void check_required(const tinyxml2::XMLElement& e, const std::string& path) const {
    if (path == "world") {
      const bool mjcf = e.Attribute("mjcf") != nullptr, map = e.Attribute("map") != nullptr;
      const bool generate = e.FirstChildElement("generate") != nullptr;
      if (!mjcf && !map && !generate) {
        fail(e.GetLineNum(), "<world> needs attribute 'mjcf' (an MJCF file) or 'map' (a map_server YAML), or a "
                             "<generate> element (a generated building)");
      }
      if (mjcf + map + generate > 1) fail(e.GetLineNum(), "<world> takes one of 'mjcf', 'map' and <generate>, not more");
    }
  }

  const std::string& source_;
  const SetContext& ctx_;
  Scenario& s_;
};

}  // namespace

Scenario parse_scenario(std::string_view xml, const std::string& source, const std::filesystem::path& base_dir,
                        const cera::ModelRegistry& models) {
  tinyxml2::XMLDocument doc;
  if (doc.Parse(xml.data(), xml.size()) != tinyxml2::XML_SUCCESS) {
    const int line = doc.ErrorLineNum() > 0 ? doc.ErrorLineNum() : 1;
    throw ScenarioError(source + ":" + std::to_string(line) + ": malformed XML (" + doc.ErrorName() + ")");
  }
  Scenario scenario;
  scenario.source = source;
  const SetContext ctx{std::filesystem::absolute(base_dir), models};
  // without a name attribute, the scenario is named after its file
  scenario.name = detail::name_from_file(std::filesystem::path(source).stem().string());
  Reader(source, ctx, scenario).read(doc);
  return scenario;
}

Scenario load_scenario(const std::filesystem::path& file, const cera::ModelRegistry& models) {
  std::string text;
  try {
    text = robots::read_input_file(file, robots::kMaxTextInputBytes);
  } catch (const std::invalid_argument& e) {
    throw ScenarioError(file.string() + ": " + e.what() + " (expected a scenario file)");
  }
  return parse_scenario(text, file.string(), std::filesystem::absolute(file).parent_path(), models);
}

}  // namespace experiments

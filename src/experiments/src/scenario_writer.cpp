// Scenario -> XML: every parameter of the table written out, so that the file alone reruns the
// episode.
#include "experiments/scenario.hpp"
#include "scenario_lists.hpp"
#include "scenario_parameters.hpp"
#include "scenario_values.hpp"

namespace experiments {

namespace {

// <events> or <expectations> with its items, or "" when there are none.
std::string list_xml(const std::string& container, const std::vector<detail::ListItemXml>& items, int depth) {
  if (items.empty()) return "";
  const std::string indent(static_cast<std::size_t>(depth) * 2, ' ');
  std::string out = indent + "<" + container + ">\n";
  for (const detail::ListItemXml& item : items) {
    out += indent + "  <" + item.element;
    for (const auto& [name, value] : item.attributes) out += " " + name + "=\"" + detail::xml_escaped(value) + "\"";
    out += "/>\n";
  }
  return out + indent + "</" + container + ">\n";
}

// The element at `path` (with its children), or "" when it would be empty.
std::string element_xml(const Scenario& s, const std::string& path, int depth) {
  std::string attributes;
  for (const detail::Parameter& p : detail::parameters()) {
    if (p.element != path) continue;
    if (const std::optional<std::string> value = p.get(s)) attributes += " " + p.attribute + "=\"" + detail::xml_escaped(*value) + "\"";
  }
  if (path == detail::kModelParamsElement) {
    for (const auto& [name, value] : s.model_params) attributes += " " + name + "=\"" + detail::format_number(value) + "\"";
  }

  std::string children;
  const bool root = path == detail::kRootElement;
  for (const std::string& child : detail::child_elements(root ? "" : path)) {
    children += element_xml(s, root ? child : path + "." + child, depth + 1);
  }
  if (root) {
    children += list_xml(detail::event_schema().container, detail::event_items(s), depth + 1);
    children += list_xml(detail::expectation_schema().container, detail::expectation_items(s), depth + 1);
  }
  if (attributes.empty() && children.empty()) return "";

  const std::string indent(static_cast<std::size_t>(depth) * 2, ' ');
  const std::string name = path.substr(path.rfind('.') + 1);
  if (children.empty()) return indent + "<" + name + attributes + "/>\n";
  return indent + "<" + name + attributes + ">\n" + children + indent + "</" + name + ">\n";
}

}  // namespace

std::string to_xml(const Scenario& scenario) {
  std::string drawn;
  if (const std::optional<robots::Pose2D>& around = scenario.start_settings.drawn_around) {
    drawn = "<!-- The start pose was drawn at random (start.random, seed " + std::to_string(scenario.seed) +
            ") from the free space reachable from (" + detail::format_number(around->x) + ", " +
            detail::format_number(around->y) + "), at least " + detail::format_number(scenario.start_settings.clearance_m) +
            " m from every wall. -->\n";
  }
  return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
         "<!-- Resolved scenario: every setting, defaults included (schema: scenarios/default.xml). -->\n" +
         drawn + element_xml(scenario, std::string(detail::kRootElement), 0);
}

}  // namespace experiments

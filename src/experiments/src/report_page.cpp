#include "report_page.hpp"

#include <map>
#include <stdexcept>

#include "report_assets.hpp"
#include "scenario_values.hpp"

namespace experiments::detail {

namespace {

// The template with each {{key}} replaced by its value, in one pass: inserted text is not
// searched again, so a script that happens to hold "{{data}}" is left alone.
std::string expand(std::string_view page, const std::map<std::string_view, std::string_view>& values) {
  std::string out;
  std::size_t at = 0;
  while (at < page.size()) {
    const std::size_t open = page.find("{{", at);
    if (open == std::string_view::npos) break;
    const std::size_t close = page.find("}}", open + 2);
    if (close == std::string_view::npos) break;
    const auto value = values.find(page.substr(open + 2, close - open - 2));
    if (value == values.end()) throw std::logic_error("report page template: unknown " + std::string(page.substr(open, close + 2 - open)));
    out.append(page.substr(at, open - at));
    out.append(value->second);
    at = close + 2;
  }
  out.append(page.substr(at));
  return out;
}

}  // namespace

std::string script_json(const nlohmann::json& data) {
  const std::string text = data.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  std::string out;
  out.reserve(text.size() + 64);
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '<' && i + 1 < text.size() && text[i + 1] == '/') {
      out += "<\\/";
      ++i;
    } else {
      out += text[i];
    }
  }
  return out;
}

std::string report_page(std::string_view page, std::string_view script, std::string_view data_json,
                        const std::string& title) {
  const std::string escaped_title = xml_escaped(title);  // &, <, >, " as HTML wants them too
  return expand(page, {{"title", escaped_title},
                       {"style", kReportStyle},
                       {"common", kReportCommonScript},
                       {"script", script},
                       {"data", data_json}});
}

}  // namespace experiments::detail

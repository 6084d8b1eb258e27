#pragma once
// A report page: one of the page templates (report/*.html) with the style, the scripts and the
// page's data put in, so that the page is one file that opens from the file system with no
// network and no server (it loads only what sits beside it: the episode's video, the plots).
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

namespace experiments::detail {

// `page` is kEpisodePageHtml or kSweepPageHtml and `script` its script; the template's
// {{style}}, {{common}}, {{script}}, {{data}} (script_json's text) and {{title}} are filled in.
std::string report_page(std::string_view page, std::string_view script, std::string_view data_json,
                        const std::string& title);

// JSON for inside <script type="application/json">: "</" written "<\/".
std::string script_json(const nlohmann::json& data);

}  // namespace experiments::detail

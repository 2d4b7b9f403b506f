#include "report/html_report.hpp"

#include <fstream>

#include "report/report_page.hpp"
#include "report/run_outputs.hpp"

namespace dfcov::sim {

namespace {

// The data sits inside <script type="application/json">: a "</script>" (or "<!--") in any
// string, such as the scenario's own text, would end the block early. JSON allows no '<'
// outside strings, and inside them "\u003c" is the same character.
std::string json_for_script(const nlohmann::json& data) {
  // Invalid UTF-8 in the scenario's text must not stop the report: it is replaced, not thrown.
  const std::string text = data.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  std::string out;
  out.reserve(text.size() + text.size() / 64);
  for (const char c : text) {
    if (c == '<') {
      out += "\\u003c";
    } else {
      out += c;
    }
  }
  return out;
}

void replace_once(std::string& text, const std::string& marker, const std::string& with) {
  const std::size_t at = text.find(marker);
  if (at != std::string::npos) text.replace(at, marker.size(), with);
}

}  // namespace

std::string report_html(const nlohmann::json& data) {
  std::string page = report_page::kHtml;
  // The data last: its text may hold anything, including the other markers.
  replace_once(page, report_page::kStyleMarker, report_page::kStyle);
  replace_once(page, report_page::kScriptMarker, report_page::kScript);
  replace_once(page, report_page::kDataMarker, json_for_script(data));
  return page;
}

std::string write_html_report(const Scenario& scenario, const RunLog& log, const std::string& out_dir) {
  const std::string summary_path = out_dir + "/summary.json";
  nlohmann::json summary;
  {
    std::ifstream in(summary_path);
    if (!in) return "cannot read " + summary_path + " for the report";
    summary = nlohmann::json::parse(in, nullptr, false);
    if (summary.is_discarded()) return "cannot parse " + summary_path + " for the report";
  }
  const std::string path = out_dir + "/report.html";
  std::ofstream out(path, std::ios::binary);
  if (!out) return "cannot write " + path;
  out << report_html(report_data(scenario, log, summary));
  return out ? std::string() : "error while writing " + path;
}

}  // namespace dfcov::sim

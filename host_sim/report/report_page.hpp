#pragma once
// The static text of report.html, embedded at build time from report/page/ (embed_text.cmake),
// so that dfsim needs no file beside it at run time.
namespace dfcov::sim::report_page {

extern const char kHtml[];    // page.html: the page, with the markers below
extern const char kStyle[];   // page.css
extern const char kScript[];  // page.js: draws every figure from the data

// Where page.html takes the other parts.
inline constexpr const char* kStyleMarker = "/*@DFCOV_STYLE@*/";
inline constexpr const char* kDataMarker = "@DFCOV_DATA@";
inline constexpr const char* kScriptMarker = "/*@DFCOV_SCRIPT@*/";

}  // namespace dfcov::sim::report_page

// report.html as a person meets it: the real dfsim runs a small scenario (effective coverage, three
// agents, 16 s, two logged maps) and headless Chromium opens the page it wrote, with no network.
//  (a) the file is one page that fetches nothing (no http(s) or protocol-relative src/href/url);
//  (b) its screenshot (1200 × 2000) is not blank: a good share of the pixels differ from the
//      page's background and there are many distinct colours;
//  (c) its script ran to the end without an error (the ready marker, an empty error box), also
//      with a "</script>" inside the scenario's own text;
//  (d) what the figures drew (the page writes it into #plotted-numbers) is what metrics.csv,
//      agents.csv and the .npy files say: the number of points of the ξ/ξ0 series and its first
//      and last value, the agents and their trajectory points and end points, the map size and
//      times, and one estimate per agent and time.
// Tolerance for the numbers: the page keeps 6 significant digits, the CSV 9, so the relative
// difference may be up to 1e-5 (5e-6 from rounding plus the CSV's own).
#include <cairo.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <map>
#include <set>
#include <string>

#include "report_test_support.hpp"
#include "dfcov_test.hpp"  // last

namespace {

namespace fs = std::filesystem;
using dfcov::test::attributes;
using dfcov::test::opening_tag;

constexpr double kRelativeTolerance = 1e-5;
constexpr std::size_t kMaxPoints = 2000;  // host_sim/report/html_report.hpp, kReportMaxPoints

struct Run {
  std::string dir;
  std::string html;
  std::string dom;
};

// An attribute the page must have written: a missing one fails the test by name (rather than
// as an exception from the number conversion that follows).
std::string need(const std::map<std::string, std::string>& shown, const char* name) {
  const auto it = shown.find(name);
  if (it == shown.end() || it->second.empty()) fail_msg("the page wrote no %s", name);
  return it->second;
}

bool close(double page, double csv) { return std::fabs(page - csv) <= kRelativeTolerance * std::fmax(1.0, std::fabs(csv)); }

void expect_close(const char* what, const std::string& page, const std::string& csv) {
  const double a = std::stod(page);
  const double b = std::stod(csv);
  if (!close(a, b)) fail_msg("%s: the page shows %s, the CSV has %s", what, page.c_str(), csv.c_str());
}

// One run of dfsim and Chromium for the whole file (a few seconds each).
Run& the_run() {
  static Run run;
  if (!run.dir.empty()) return run;
  run.dir = dfcov::test::fresh_out_dir("in-process");
  assert_false(run.dir.empty());
  assert_int_equal(dfcov::test::run_dfsim(std::string(DFCOV_SCENARIO_DIR) + "/effective_coverage_small.toml", run.dir), 0);
  run.html = run.dir + "/report.html";
  double seconds = 0.0;
  run.dom = dfcov::test::dumped_dom(run.html, run.dir, &seconds);
  std::printf("report.html: %ju bytes; chromium --dump-dom took %.1f s\n",
              static_cast<std::uintmax_t>(fs::file_size(run.html)), seconds);
  return run;
}

// The first reference in `html` to something outside the file: a src= or href= or url( whose
// value starts with http:, https: or //, an @import, a <link> or a <script src=>. Empty if
// none. (A hand-written scan: GCC 12 warns inside <regex> under the sanitizer flags.)
std::string remote_reference(const std::string& html) {
  std::string text(html.size(), ' ');
  std::transform(html.begin(), html.end(), text.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  const auto skip_space = [&](std::size_t at) {
    while (at < text.size() && std::isspace(static_cast<unsigned char>(text[at]))) ++at;
    return at;
  };
  const auto remote_value_at = [&](std::size_t at) {
    at = skip_space(at);
    if (at < text.size() && (text[at] == '"' || text[at] == '\'')) at = skip_space(at + 1);
    for (const char* scheme : {"http:", "https:", "//"}) {
      if (text.compare(at, std::strlen(scheme), scheme) == 0) return true;
    }
    return false;
  };
  for (const char* attribute : {"src", "href"}) {
    for (std::size_t at = text.find(attribute); at != std::string::npos; at = text.find(attribute, at + 1)) {
      const std::size_t eq = skip_space(at + std::strlen(attribute));
      if (eq < text.size() && text[eq] == '=' && remote_value_at(eq + 1)) return html.substr(at, 60);
    }
  }
  for (std::size_t at = text.find("url("); at != std::string::npos; at = text.find("url(", at + 1)) {
    if (remote_value_at(at + 4)) return html.substr(at, 60);
  }
  for (const char* tag : {"@import", "<link"}) {
    const std::size_t at = text.find(tag);
    if (at != std::string::npos) return html.substr(at, 60);
  }
  for (std::size_t at = text.find("<script"); at != std::string::npos; at = text.find("<script", at + 1)) {
    const std::string opening = text.substr(at, text.find('>', at) - at);
    for (std::size_t src = opening.find("src"); src != std::string::npos; src = opening.find("src", src + 1)) {
      const std::size_t eq = src + 3;
      std::size_t k = eq;
      while (k < opening.size() && std::isspace(static_cast<unsigned char>(opening[k]))) ++k;
      if (k < opening.size() && opening[k] == '=') return html.substr(at, 60);
    }
  }
  return {};
}

void the_report_is_one_page_that_fetches_nothing(void** /*state*/) {
  const Run& run = the_run();
  const std::string html = dfcov::test::read_file(run.html);
  assert_true(html.rfind("<!DOCTYPE html>", 0) == 0);
  // Anything that would load from elsewhere: a link, a script or image source, a CSS import or url().
  const std::string where = remote_reference(html);
  if (!where.empty()) fail_msg("report.html loads from elsewhere: ...%s...", where.c_str());
  // The data is embedded once, as JSON.
  assert_non_null(std::strstr(html.c_str(), "<script type=\"application/json\" id=\"report-data\">"));
  assert_true(fs::file_size(run.html) < 1000000);
}

void the_screenshot_is_not_blank(void** /*state*/) {
  const Run& run = the_run();
  const std::string png = run.dir + "/screenshot.png";
  std::vector<std::string> args = dfcov::test::chromium_args(run.dir + "/chromium-profile");
  args.insert(args.end(), {"--window-size=1200,2000", "--screenshot=" + png, "file://" + run.html});
  double seconds = 0.0;
  assert_int_equal(dfcov::test::run_program(args, run.dir + "/chromium-screenshot.log", &seconds), 0);
  cairo_surface_t* picture = cairo_image_surface_create_from_png(png.c_str());
  assert_int_equal(cairo_surface_status(picture), CAIRO_STATUS_SUCCESS);
  const int width = cairo_image_surface_get_width(picture);
  const int height = cairo_image_surface_get_height(picture);
  const int stride = cairo_image_surface_get_stride(picture);
  const unsigned char* bytes = cairo_image_surface_get_data(picture);
  assert_int_equal(width, 1200);
  assert_int_equal(height, 2000);
  // The background is the most common colour; everything else was drawn.
  std::map<std::uint32_t, long> counts;
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      std::uint32_t pixel = 0;
      std::memcpy(&pixel, bytes + y * stride + 4 * x, 4);
      ++counts[pixel & 0xFFFFFFu];
    }
  }
  long background = 0;
  std::set<std::uint32_t> coarse;  // 4 bits a channel: colours, not anti-aliasing shades
  for (const auto& [pixel, n] : counts) {
    background = std::max(background, n);
    coarse.insert(((pixel >> 20U) & 0xFU) << 8U | ((pixel >> 12U) & 0xFU) << 4U | ((pixel >> 4U) & 0xFU));
  }
  cairo_surface_destroy(picture);
  const double drawn = 1.0 - static_cast<double>(background) / (static_cast<double>(width) * height);
  std::printf("screenshot: %.1f %% of the pixels drawn, %zu colours (%zu at 4 bits a channel); chromium took %.1f s\n",
              100.0 * drawn, counts.size(), coarse.size(), seconds);
  assert_true(drawn >= 0.15);
  assert_true(coarse.size() >= 40);
}

void the_page_script_ran_without_errors(void** /*state*/) {
  const Run& run = the_run();
  assert_false(run.dom.empty());
  const std::string status = opening_tag(run.dom, "report-status");
  if (attributes(status)["data-ready"] != "yes") fail_msg("not ready: %s", status.c_str());
  assert_string_equal(dfcov::test::leading_text(run.dom, "report-status").c_str(), "ready");
  const std::string errors = dfcov::test::leading_text(run.dom, "report-errors");
  if (!errors.empty()) fail_msg("script errors: %s", errors.c_str());
  assert_false(opening_tag(run.dom, "report-errors").empty());
  // Every section is there (no health section in-process).
  for (const char* id : {"summary", "over-time", "trajectories", "maps", "modes", "scenario", "plotted"}) {
    if (opening_tag(run.dom, id).empty()) fail_msg("no section %s", id);
  }
  assert_true(opening_tag(run.dom, "health").empty());
}

void a_script_end_tag_in_the_scenario_text_does_not_break_the_page(void** /*state*/) {
  const std::string dir = dfcov::test::fresh_out_dir("script-tag");
  const std::string description = "a </script><script>throw new Error('injected')</script> & <!-- in the text";
  assert_int_equal(dfcov::test::run_dfsim(std::string(DFCOV_SCENARIO_DIR) + "/effective_coverage_small.toml", dir,
                                          {"--set", "description=\"" + description + "\"", "--set", "time.duration_s=2.0",
                                           "--set", "output.task_map_times_s=[2.0]"}),
                   0);
  const std::string dom = dfcov::test::dumped_dom(dir + "/report.html", dir);
  assert_string_equal(attributes(opening_tag(dom, "report-status"))["data-ready"].c_str(), "yes");
  assert_true(dfcov::test::leading_text(dom, "report-errors").empty());
  // Shown as text, not run.
  assert_non_null(std::strstr(dom.c_str(), "a &lt;/script&gt;&lt;script&gt;throw new Error('injected')&lt;/script&gt; &amp; &lt;!-- in the text"));
}

void the_figures_show_the_numbers_of_the_csv_files(void** /*state*/) {
  const Run& run = the_run();
  std::map<std::string, std::string> shown = attributes(opening_tag(run.dom, "plotted-numbers"));
  const auto metrics = dfcov::test::read_csv(run.dir + "/metrics.csv");
  const auto agents = dfcov::test::read_csv(run.dir + "/agents.csv");
  assert_true(metrics.size() > 10 && metrics.size() <= kMaxPoints);
  std::printf("metrics.csv: %zu rows; the page: %s points, xi/xi0 from %s to %s\n", metrics.size(),
              need(shown, "data-xi-points").c_str(), need(shown, "data-xi-first").c_str(), need(shown, "data-xi-last").c_str());

  // ξ/ξ0 and the covered fraction: every logged row, first and last value.
  assert_int_equal(std::stoul(need(shown, "data-xi-points")), metrics.size());
  expect_close("first xi/xi0", need(shown, "data-xi-first"), metrics.front().at("xi_norm"));
  expect_close("last xi/xi0", need(shown, "data-xi-last"), metrics.back().at("xi_norm"));
  assert_int_equal(std::stoul(need(shown, "data-covered-points")), metrics.size());
  expect_close("last covered fraction", need(shown, "data-covered-last"), metrics.back().at("covered_fraction"));

  // The agents, their trajectory points and where each ended (agents.csv, in the order of ids).
  std::vector<std::string> ids;
  std::map<std::string, std::size_t> rows_of;
  std::map<std::string, std::pair<std::string, std::string>> last_of;
  for (const auto& row : agents) {
    const std::string& id = row.at("id");
    if (rows_of[id]++ == 0) ids.push_back(id);
    last_of[id] = {row.at("x"), row.at("y")};
  }
  assert_int_equal(std::stoul(need(shown, "data-agents")), ids.size());
  std::string id_list;
  for (const std::string& id : ids) id_list += (id_list.empty() ? "" : ",") + id;
  assert_string_equal(need(shown, "data-agent-ids").c_str(), id_list.c_str());
  const std::vector<std::string> points = dfcov::test::split(need(shown, "data-trajectory-points"), ',');
  const std::vector<std::string> ends = dfcov::test::split(need(shown, "data-trajectory-ends"), ',');
  assert_int_equal(points.size(), ids.size());
  assert_int_equal(ends.size(), ids.size());
  for (std::size_t i = 0; i < ids.size(); ++i) {
    assert_int_equal(std::stoul(points[i]), rows_of[ids[i]]);
    const std::vector<std::string> xy = dfcov::test::split(ends[i], ' ');
    assert_int_equal(xy.size(), 2);
    expect_close("final x", xy[0], last_of[ids[i]].first);
    expect_close("final y", xy[1], last_of[ids[i]].second);
  }
  assert_int_equal(std::stoul(need(shown, "data-pair-series")), ids.size() * (ids.size() - 1) / 2);

  // The maps: one slider step per logged time, the grid of the .npy files, one estimate per
  // agent and time.
  std::set<std::string> tags;
  std::map<std::string, int> estimates_of;
  for (const auto& entry : fs::directory_iterator(run.dir)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("task_map_", 0) == 0 && entry.path().extension() == ".npy") {
      tags.insert(name.substr(9, name.size() - 9 - 4));
    }
    if (name.rfind("estimate_", 0) == 0 && entry.path().extension() == ".npy") {
      ++estimates_of[name.substr(9, name.find('_', 9) - 9)];
    }
  }
  assert_int_equal(tags.size(), 2);
  assert_int_equal(std::stoul(need(shown, "data-map-times")), tags.size());
  for (const std::string& tag : tags) {
    for (const char* kind : {"task_map_", "ctdf_"}) {
      const auto shape = dfcov::test::npy_shape(run.dir + "/" + std::string(kind) + tag + ".npy");
      assert_int_equal(std::stoi(need(shown, "data-map-rows")), shape.first);
      assert_int_equal(std::stoi(need(shown, "data-map-cols")), shape.second);
    }
    for (const std::string& id : ids) {
      const auto shape = dfcov::test::npy_shape(run.dir + "/estimate_" + id + "_" + tag + ".npy");
      assert_int_equal(std::stoi(need(shown, "data-map-rows")), shape.first);
      assert_int_equal(std::stoi(need(shown, "data-map-cols")), shape.second);
    }
  }
  assert_int_equal(std::stoi(need(shown, "data-map-rows")), 48);  // a 24 m square of 0.5 m cells
  assert_int_equal(estimates_of.size(), ids.size());
  for (const auto& [id, n] : estimates_of) assert_int_equal(n, tags.size());
  assert_int_equal(std::stoul(need(shown, "data-estimate-agents")), ids.size());
  assert_string_equal(need(shown, "data-health-agents").c_str(), "none");
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(the_report_is_one_page_that_fetches_nothing),
      cmocka_unit_test(the_screenshot_is_not_blank),
      cmocka_unit_test(the_page_script_ran_without_errors),
      cmocka_unit_test(a_script_end_tag_in_the_scenario_text_does_not_break_the_page),
      cmocka_unit_test(the_figures_show_the_numbers_of_the_csv_files),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}

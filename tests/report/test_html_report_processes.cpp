// report.html of a process-mode run: every robot a dfagent over DDS, ideal actuation (no CAN,
// so it runs natively). The page must carry the robots' health from summary.json's "processes"
// (one row per agent, the actuation, no drives), draw everything else as in-process, and say
// that the agents' estimates are not known here (they stay inside the dfagents).
#include <cstring>
#include <filesystem>

#include "report_test_support.hpp"
#include "dfcov_test.hpp"  // last

namespace {

namespace fs = std::filesystem;
using dfcov::test::attributes;
using dfcov::test::opening_tag;

void the_process_report_shows_the_robots_health(void** /*state*/) {
  const std::string dir = dfcov::test::fresh_out_dir("processes");
  assert_false(dir.empty());
  assert_int_equal(dfcov::test::run_dfsim(std::string(DFCOV_SCENARIO_DIR) + "/effective_coverage_small.toml", dir,
                                          {"--mode", "processes", "--actuation", "ideal"}),
                   0);
  const std::string html = dir + "/report.html";
  double seconds = 0.0;
  const std::string dom = dfcov::test::dumped_dom(html, dir, &seconds);
  std::printf("report.html: %ju bytes; chromium --dump-dom took %.1f s\n",
              static_cast<std::uintmax_t>(fs::file_size(html)), seconds);
  assert_false(dom.empty());
  const std::string status = opening_tag(dom, "report-status");
  if (attributes(status)["data-ready"] != "yes") fail_msg("not ready: %s", status.c_str());
  const std::string errors = dfcov::test::leading_text(dom, "report-errors");
  if (!errors.empty()) fail_msg("script errors: %s", errors.c_str());

  // The health section: one row per agent under a header row, the actuation named.
  const std::string health = opening_tag(dom, "health");
  if (health.empty()) fail_msg("no health section");
  assert_string_equal(attributes(health)["data-agents"].c_str(), "3");
  const std::size_t table = dom.find("id=\"health-table\"");
  assert_true(table != std::string::npos);
  const std::string rows = dom.substr(table, dom.find("</table>", table) - table);
  std::size_t tr = 0;
  for (std::size_t at = rows.find("<tr"); at != std::string::npos; at = rows.find("<tr", at + 1)) ++tr;
  assert_int_equal(tr, 1 + 3);
  assert_non_null(std::strstr(rows.c_str(), "none (ideal actuation)"));
  // Each robot's own account of its health, from its last AgentStatus.
  for (const char* head : {"<th>loop overruns</th>", "<th>rejected samples</th>", "<th>faults</th>"}) {
    if (std::strstr(rows.c_str(), head) == nullptr) fail_msg("no column %s", head);
  }
  assert_non_null(std::strstr(dom.c_str(), "Actuation ideal"));

  std::map<std::string, std::string> shown = attributes(opening_tag(dom, "plotted-numbers"));
  assert_string_equal(shown["data-health-agents"].c_str(), "3");
  assert_string_equal(shown["data-agents"].c_str(), "3");
  assert_string_equal(shown["data-estimate-agents"].c_str(), "0");
  assert_non_null(std::strstr(dom.c_str(), "in process mode they stay inside the dfagents"));
  const auto metrics = dfcov::test::read_csv(dir + "/metrics.csv");
  assert_string_equal(shown["data-xi-points"].c_str(), std::to_string(metrics.size()).c_str());
  for (const auto& entry : fs::directory_iterator(dir)) {
    assert_true(entry.path().filename().string().rfind("estimate_", 0) != 0 ||
                entry.path().extension() != ".npy");
  }
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(the_process_report_shows_the_robots_health),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}

// The pieces of report.html without a browser: thinning a long series (first and last row
// kept, at most kReportMaxPoints, the closest approach of each stretch kept), the one-byte grid
// encoding against a decoder written here, base64 against RFC 4648's examples, the page's
// escaping of "</script>" in its data, and the data of a real in-process run (one estimate per
// agent and logged time; none for a task that keeps none).
#include <cmath>
#include <cstring>
#include <limits>
#include <string>

#include "report/grid_encoding.hpp"
#include "report/html_report.hpp"
#include "report/report_thinning.hpp"
#include "../sim/sim_test_support.hpp"
#include "dfcov_test.hpp"  // last

namespace {

using dfcov::sim::kReportMaxPoints;

void thinning_keeps_the_ends_and_the_bound(void** /*state*/) {
  for (const std::size_t n : {0u, 1u, 2u, 7u, 1999u, 2000u, 2001u, 4001u, 8000u, 123457u}) {
    const std::vector<std::size_t> rows = dfcov::sim::thinned_rows(n, kReportMaxPoints);
    if (n == 0) {
      assert_true(rows.empty());
      continue;
    }
    assert_true(rows.size() <= kReportMaxPoints);
    assert_int_equal(rows.front(), 0);
    assert_int_equal(rows.back(), n - 1);
    if (n <= kReportMaxPoints) assert_int_equal(rows.size(), n);
    if (n > kReportMaxPoints) assert_true(rows.size() >= kReportMaxPoints / 2);
    for (std::size_t k = 1; k < rows.size(); ++k) assert_true(rows[k] > rows[k - 1]);
  }
}

void stretch_minima_keep_the_closest_approach(void** /*state*/) {
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> d(10000, 5.0);
  d[4321] = 0.25;  // between two kept rows
  d[9999] = 3.0;
  const std::vector<std::size_t> rows = dfcov::sim::thinned_rows(d.size(), kReportMaxPoints);
  const std::vector<double> minima = dfcov::sim::stretch_minima(d, rows);
  assert_int_equal(minima.size(), rows.size());
  double lowest = inf;
  for (const double v : minima) lowest = std::fmin(lowest, v);
  assert_true(lowest == 0.25);
  assert_true(minima.back() == 3.0);
  // No obstacle at all: +inf stays (written null), it does not become a number.
  const std::vector<double> none = dfcov::sim::stretch_minima(std::vector<double>(5, inf), {0, 2, 4});
  for (const double v : none) assert_true(std::isinf(v));
}

void significant_digits_are_short_and_close(void** /*state*/) {
  assert_true(dfcov::sim::significant(0.123456789, 6) == 0.123457);
  assert_true(dfcov::sim::significant(-98765.4321, 6) == -98765.4);
  assert_true(std::isnan(dfcov::sim::significant(std::nan(""), 6)));
  assert_string_equal(nlohmann::json(dfcov::sim::significant(1.0 / 3.0, 6)).dump().c_str(), "0.333333");
}

void base64_matches_the_rfc_examples(void** /*state*/) {
  const auto b64 = [](const char* text) {
    return dfcov::sim::base64(std::vector<unsigned char>(text, text + std::strlen(text)));
  };
  assert_string_equal(b64("").c_str(), "");
  assert_string_equal(b64("f").c_str(), "Zg==");
  assert_string_equal(b64("fo").c_str(), "Zm8=");
  assert_string_equal(b64("foo").c_str(), "Zm9v");
  assert_string_equal(b64("foob").c_str(), "Zm9vYg==");
  assert_string_equal(b64("fooba").c_str(), "Zm9vYmE=");
  assert_string_equal(b64("foobar").c_str(), "Zm9vYmFy");
}

// Decodes as the page does: v = min + q/254 · (max − min); 255 is no value.
std::vector<double> decoded(const nlohmann::json& grid) {
  static const std::string kAlphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  const std::string text = grid["bytes"].get<std::string>();
  std::vector<unsigned char> bytes;
  for (std::size_t k = 0; k + 4 <= text.size(); k += 4) {
    unsigned triple = 0;
    int pad = 0;
    for (int j = 0; j < 4; ++j) {
      const char c = text[k + static_cast<std::size_t>(j)];
      triple = triple << 6U | (c == '=' ? 0u : static_cast<unsigned>(kAlphabet.find(c)));
      pad += c == '=' ? 1 : 0;
    }
    bytes.push_back(static_cast<unsigned char>(triple >> 16U));
    if (pad < 2) bytes.push_back(static_cast<unsigned char>(triple >> 8U));
    if (pad < 1) bytes.push_back(static_cast<unsigned char>(triple));
  }
  const double lo = grid["min"].get<double>();
  const double hi = grid["max"].get<double>();
  std::vector<double> out;
  for (const unsigned char q : bytes) out.push_back(q == 255 ? std::nan("") : lo + q / 254.0 * (hi - lo));
  return out;
}

void a_grid_survives_its_encoding_to_half_a_level(void** /*state*/) {
  std::vector<double> values;
  for (int k = 0; k < 1000; ++k) values.push_back(3.0 * std::sin(0.05 * k) + 1.0);
  values[17] = std::nan("");
  const nlohmann::json grid = dfcov::sim::encode_grid(values);
  const std::vector<double> back = decoded(grid);
  assert_int_equal(back.size(), values.size());
  const double level = (grid["max"].get<double>() - grid["min"].get<double>()) / 254.0;
  for (std::size_t k = 0; k < values.size(); ++k) {
    if (k == 17) {
      assert_true(std::isnan(back[k]));
      continue;
    }
    if (std::fabs(back[k] - values[k]) > 0.5 * level + 1e-12) fail_msg("cell %zu: %g -> %g", k, values[k], back[k]);
  }
  // A flat grid (nothing covered yet) has one level.
  const std::vector<double> flat = decoded(dfcov::sim::encode_grid(std::vector<double>(9, 0.0)));
  for (const double v : flat) assert_true(v == 0.0);
}

void the_page_escapes_its_data_and_fills_every_marker(void** /*state*/) {
  const std::string page = dfcov::sim::report_html({{"text", "</script><!-- <b>"}});
  assert_null(std::strstr(page.c_str(), "</script><!--"));
  assert_non_null(std::strstr(page.c_str(), "\\u003c/script>\\u003c!-- \\u003cb>"));
  for (const char* marker : {"@DFCOV_DATA@", "@DFCOV_STYLE@", "@DFCOV_SCRIPT@"}) {
    assert_null(std::strstr(page.c_str(), marker));
  }
  // Exactly the page's own scripts: the error catcher, the data block and the drawing script.
  std::size_t ends = 0;
  for (std::size_t at = page.find("</script>"); at != std::string::npos; at = page.find("</script>", at + 1)) ++ends;
  assert_int_equal(ends, 3);
}

void an_effective_run_records_every_agents_estimate_at_the_map_times(void** /*state*/) {
  dfcov::sim::Scenario s = dfcov::test::load_shipped("effective_coverage_small.toml");
  s.duration_s = 4.0;
  s.task_map_times_s = {0.0, 2.0, 4.0};
  const dfcov::sim::RunLog log = dfcov::test::run_or_die(s);
  assert_int_equal(log.maps.size(), 3);
  for (const dfcov::sim::MapSnapshot& snap : log.maps) {
    assert_int_equal(snap.estimates.size(), s.agents.size());
    for (const std::vector<double>& e : snap.estimates) assert_int_equal(e.size(), s.grid.cell_count());
  }
  // What an agent knows grows: its own samples at least.
  double first = 0.0;
  double last = 0.0;
  for (const double v : log.maps.front().estimates[0]) first += v;
  for (const double v : log.maps.back().estimates[0]) last += v;
  assert_true(last > first);
  const nlohmann::json data = dfcov::sim::report_data(s, log, nlohmann::json::object());
  assert_int_equal(data["maps"]["estimates"].size(), s.agents.size());
  assert_int_equal(data["maps"]["estimates"]["1"].size(), 3);
  assert_int_equal(data["maps"]["desired"].size(), 3);
  assert_int_equal(data["agents"].size(), s.agents.size());
  assert_true(data["agents"][0]["estimate_error"].is_array());
}

void a_deployment_run_has_no_estimates_and_long_series_are_thinned(void** /*state*/) {
  dfcov::sim::Scenario s = dfcov::test::load_shipped("deployment_uniform.toml");
  s.duration_s = 1.0;
  s.task_map_times_s = {1.0};
  dfcov::sim::RunLog log = dfcov::test::run_or_die(s);
  assert_true(log.maps.front().estimates.empty());
  // A long run: 5001 logged rows of metrics and of each agent.
  const dfcov::sim::MetricsRow metric = log.metrics.front();
  const std::vector<dfcov::sim::AgentRow> first_agents(log.agents.begin(), log.agents.begin() + static_cast<long>(s.agents.size()));
  log.metrics.clear();
  log.agents.clear();
  for (int k = 0; k <= 5000; ++k) {
    dfcov::sim::MetricsRow m = metric;
    m.t_s = 0.1 * k;
    m.xi_norm = 1.0 - k / 5000.0 * 0.75;
    log.metrics.push_back(m);
    for (dfcov::sim::AgentRow a : first_agents) {
      a.t_s = m.t_s;
      log.agents.push_back(a);
    }
  }
  const nlohmann::json data = dfcov::sim::report_data(s, log, nlohmann::json::object());
  assert_true(data["maps"]["estimates"].empty());
  const nlohmann::json& xi = data["metrics"]["xi_norm"];
  assert_true(xi.size() <= kReportMaxPoints && xi.size() > kReportMaxPoints / 2);
  assert_true(xi.front().get<double>() == 1.0);
  assert_true(xi.back().get<double>() == 0.25);
  assert_int_equal(data["metrics"]["rows"].get<int>(), 5001);
  assert_int_equal(data["agents"][0]["x"].size(), xi.size());
  assert_true(data["agents"][0]["estimate_error"].is_null());  // a deployment task keeps no estimate
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(thinning_keeps_the_ends_and_the_bound),
      cmocka_unit_test(stretch_minima_keep_the_closest_approach),
      cmocka_unit_test(significant_digits_are_short_and_close),
      cmocka_unit_test(base64_matches_the_rfc_examples),
      cmocka_unit_test(a_grid_survives_its_encoding_to_half_a_level),
      cmocka_unit_test(the_page_escapes_its_data_and_fills_every_marker),
      cmocka_unit_test(an_effective_run_records_every_agents_estimate_at_the_map_times),
      cmocka_unit_test(a_deployment_run_has_no_estimates_and_long_series_are_thinned),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}

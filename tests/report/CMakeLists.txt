# report.html (host_sim/report/html_report.*): its parts without a browser, and the page as a
# person sees it, from the real dfsim in headless Chromium (Debian package chromium,
# scripts/install-deps.sh). Label `report`.
find_package(PkgConfig REQUIRED)
pkg_check_modules(REPORT_CAIRO REQUIRED IMPORTED_TARGET cairo)
find_package(nlohmann_json REQUIRED)
# A missing Chromium fails the browser tests by name instead of skipping them.
find_program(DFCOV_CHROMIUM NAMES chromium chromium-browser)
if(NOT DFCOV_CHROMIUM)
  set(DFCOV_CHROMIUM /usr/bin/chromium)
endif()

dfcov_add_test(NAME test_html_report_parts SOURCES test_html_report_parts.cpp
               LIBS dfcov_sim nlohmann_json::nlohmann_json LABELS report)
target_compile_definitions(test_html_report_parts PRIVATE DFCOV_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")

# dfcov_add_browser_test(NAME name SOURCES ... [LABELS extra ...]): runs dfsim as a child, then Chromium.
function(dfcov_add_browser_test)
  cmake_parse_arguments(T "" "NAME" "SOURCES;LABELS" ${ARGN})
  dfcov_add_test(NAME ${T_NAME} SOURCES ${T_SOURCES} LIBS dfcov_common PkgConfig::REPORT_CAIRO LABELS report ${T_LABELS})
  target_compile_definitions(${T_NAME} PRIVATE
    DFCOV_DFSIM_PATH="$<TARGET_FILE:dfsim>"
    DFCOV_CHROMIUM_PATH="${DFCOV_CHROMIUM}"
    DFCOV_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
  add_dependencies(${T_NAME} dfsim)
  set_tests_properties(${T_NAME} PROPERTIES TIMEOUT 600)
endfunction()

dfcov_add_browser_test(NAME test_html_report SOURCES test_html_report.cpp)
# Process mode with ideal actuation: dfagents over DDS (loopback), no CAN, natively. Labelled
# `processes` too, so that it runs where the other process-mode tests run (not under ASan).
if(TARGET dfcov_sim_processes AND TARGET dfagent)
  dfcov_add_browser_test(NAME test_html_report_processes SOURCES test_html_report_processes.cpp LABELS processes)
  add_dependencies(test_html_report_processes dfagent)
  set_property(TEST test_html_report_processes APPEND PROPERTY ENVIRONMENT "${DFCOV_CYCLONEDDS_ENV}")
endif()

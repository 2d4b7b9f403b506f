# The host simulator: ordinary modern C++ around the restricted controller library.
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)

add_subdirectory(world)
add_subdirectory(scenario)
add_subdirectory(output)
add_subdirectory(drives)

# report.html's page text (report/page/) compiled into dfsim, regenerated whenever a page
# file changes: dfsim reads nothing beside itself at run time.
set(DFCOV_REPORT_PAGE_SOURCES)
foreach(part html:kHtml css:kStyle js:kScript)
  string(REPLACE ":" ";" part "${part}")
  list(GET part 0 extension)
  list(GET part 1 name)
  set(input ${CMAKE_CURRENT_SOURCE_DIR}/report/page/page.${extension})
  set(output ${CMAKE_CURRENT_BINARY_DIR}/report_page_${extension}.cpp)
  add_custom_command(OUTPUT ${output}
    COMMAND ${CMAKE_COMMAND} -DINPUT=${input} -DOUTPUT=${output} -DNAME=${name}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/report/embed_text.cmake
    DEPENDS ${input} ${CMAKE_CURRENT_SOURCE_DIR}/report/embed_text.cmake
    COMMENT "Embedding report/page/page.${extension}")
  list(APPEND DFCOV_REPORT_PAGE_SOURCES ${output})
endforeach()
# estimate_gap.cpp's maxima and ground_truth.cpp's row sums are taken in any order (OpenMP's
# simd pragma only, no runtime). Clang warns where it cannot vectorise such a loop (it cannot
# under the sanitizers), which -Werror would make an error: the loop is correct either way.
set_source_files_properties(runner/estimate_gap.cpp world/ground_truth.cpp PROPERTIES COMPILE_OPTIONS
  "-fopenmp-simd;$<$<CXX_COMPILER_ID:Clang>:-Wno-pass-failed>")
# A page file may be longer than the smallest string literal the standard promises (-Wpedantic).
set_source_files_properties(${DFCOV_REPORT_PAGE_SOURCES} PROPERTIES COMPILE_OPTIONS -Wno-overlength-strings)

add_library(dfcov_sim STATIC
  world/ground_truth.cpp
  world/true_connectivity.cpp
  runner/connectivity_rounds.cpp
  runner/estimate_gap.cpp
  runner/in_process_runner.cpp
  runner/message_bus.cpp
  runner/sent_values.cpp
  runner/step_recorder.cpp
  report/csv_outputs.cpp
  report/summary_json.cpp
  report/run_pictures.cpp
  report/connectivity_pictures.cpp
  report/connectivity_summary.cpp
  report/obstacle_summary.cpp
  report/obstacle_overlay.cpp
  report/run_outputs.cpp
  report/run_comparison.cpp
  report/html_report.cpp
  report/html_report_data.cpp
  report/grid_encoding.cpp
  report/report_thinning.cpp
  ${DFCOV_REPORT_PAGE_SOURCES}
  sweep/sweep_plan.cpp
  sweep/sweep_results.cpp
  sweep/sweep_runner.cpp
)
target_include_directories(dfcov_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dfcov_sim PUBLIC dfcov_controller dfcov_sim_scenario dfcov_sim_plot dfcov_version
                               PRIVATE nlohmann_json::nlohmann_json)
dfcov_warnings(dfcov_sim)

# The process mode needs the DDS link and SocketCAN (Linux).
set(DFCOV_SIM_HAS_PROCESSES OFF)
if(DFCOV_BUILD_DDS AND CMAKE_SYSTEM_NAME STREQUAL "Linux")
  set(DFCOV_SIM_HAS_PROCESSES ON)
  add_subdirectory(processes)
  add_subdirectory(launcher)  # dflaunch: the mission for real robots (docs/launcher.md)
endif()

add_executable(dfsim app/dfsim_main.cpp)
target_link_libraries(dfsim PRIVATE dfcov_sim CLI11::CLI11 dfcov_version)
if(DFCOV_SIM_HAS_PROCESSES)
  target_link_libraries(dfsim PRIVATE dfcov_sim_processes)
  target_compile_definitions(dfsim PRIVATE DFCOV_SIM_HAS_PROCESSES=1
                                           DFCOV_SIM_VCAN_RUNNER="${PROJECT_SOURCE_DIR}/scripts/run-with-vcan.sh")
endif()
dfcov_warnings(dfsim)

# Emulated motor drives on a real SocketCAN interface.
add_executable(dfdrives app/dfdrives_main.cpp)
target_include_directories(dfdrives PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dfdrives PRIVATE dfcov_sim_drives dfcov_socketcan dfcov_runtime CLI11::CLI11 dfcov_version)
dfcov_warnings(dfdrives)

# Fuzz targets (docs/fuzzing.md). Each is one LLVMFuzzerTestOneInput over one input path of the
# product and a seed corpus in corpus/<name>/.
#  - With DFCOV_FUZZ (the `fuzz` preset: clang, libFuzzer, ASan + UBSan) each is a libFuzzer
#    program, and its test (label fuzz) mutates its corpus for DFCOV_FUZZ_SECONDS.
#  - Otherwise (every other preset) each is linked with fuzz_replay_main.cpp, and its test
#    (label unit) replays the corpus and every input that once failed (corpus/<name>/regressions).
option(DFCOV_FUZZ "Build the fuzz targets with libFuzzer (clang) and run them for a fixed time" OFF)
set(DFCOV_FUZZ_SECONDS 20 CACHE STRING "Seconds each fuzz target runs in its test")

add_custom_target(fuzz_all)

function(dfcov_add_fuzz_target)
  cmake_parse_arguments(F "" "NAME" "SOURCES;LIBS" ${ARGN})
  set(target fuzz_${F_NAME})
  set(corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${F_NAME})
  add_executable(${target} ${F_SOURCES})
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${target} PRIVATE ${F_LIBS})
  set_target_properties(${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin/fuzz)
  dfcov_warnings(${target})
  add_dependencies(fuzz_all ${target})
  if(DFCOV_FUZZ)
    target_link_options(${target} PRIVATE -fsanitize=fuzzer)
    # New inputs go to a work folder in the build tree; the seed corpus is only read.
    set(work ${CMAKE_BINARY_DIR}/fuzz-work/${F_NAME})
    file(MAKE_DIRECTORY ${work})
    add_test(NAME ${target} COMMAND ${target} -max_total_time=${DFCOV_FUZZ_SECONDS} -timeout=10
                                     -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix=${work}/
                                     ${work} ${corpus})
    set_tests_properties(${target} PROPERTIES LABELS fuzz TIMEOUT 600)
  else()
    target_sources(${target} PRIVATE fuzz_replay_main.cpp)
    add_test(NAME ${target}_replay COMMAND ${target} ${corpus})
    set_tests_properties(${target}_replay PROPERTIES LABELS unit)
  endif()
endfunction()

dfcov_add_fuzz_target(NAME can_frames SOURCES fuzz_can_frames.cpp LIBS dfcov_drive)
if(TARGET dfcov_agent_io)
  dfcov_add_fuzz_target(NAME dds_samples SOURCES fuzz_dds_samples.cpp LIBS dfcov_agent_io dfcov_controller)
  # Writes the seed corpus of dds_samples (well-formed samples of every kind); run by hand
  # after the IDL changes: bin/fuzz/make_dds_seeds tests/fuzz/corpus/dds_samples
  add_executable(make_dds_seeds make_dds_seeds.cpp)
  target_link_libraries(make_dds_seeds PRIVATE dfcov_agent_io)
  set_target_properties(make_dds_seeds PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin/fuzz)
  dfcov_warnings(make_dds_seeds)
endif()
if(TARGET dfcov_agent_file)
  dfcov_add_fuzz_target(NAME agent_text SOURCES fuzz_agent_text.cpp LIBS dfcov_agent_file)
endif()
if(TARGET dfcov_sim_scenario)
  dfcov_add_fuzz_target(NAME scenario_text SOURCES fuzz_scenario_text.cpp LIBS dfcov_sim_scenario)
  dfcov_add_fuzz_target(NAME raster_csv SOURCES fuzz_raster_csv.cpp LIBS dfcov_sim_scenario)
endif()

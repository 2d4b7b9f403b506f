# Whole scenarios in the in-process simulator against expected results.
dfcov_add_test(NAME test_deployment_scenarios SOURCES test_deployment_scenarios.cpp LIBS dfcov_sim LABELS scenario)
dfcov_add_test(NAME test_discrete_safety SOURCES test_discrete_safety.cpp LIBS dfcov_sim LABELS scenario)
dfcov_add_test(NAME test_run_outputs SOURCES test_run_outputs.cpp LIBS dfcov_sim LABELS scenario)
dfcov_add_test(NAME test_effective_coverage SOURCES test_effective_coverage.cpp LIBS dfcov_sim LABELS scenario)
foreach(t test_deployment_scenarios test_discrete_safety test_run_outputs test_effective_coverage)
  target_compile_definitions(${t} PRIVATE DFCOV_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
endforeach()

# Whole scenarios in the in-process simulator against expected results.
dfcov_add_test(NAME test_deployment_scenarios SOURCES test_deployment_scenarios.cpp LIBS dfcov_sim LABELS scenario)
dfcov_add_test(NAME test_discrete_safety SOURCES test_discrete_safety.cpp LIBS dfcov_sim LABELS scenario)
dfcov_add_test(NAME test_run_outputs SOURCES test_run_outputs.cpp LIBS dfcov_sim LABELS scenario)
# The simulated radio and the estimate-gap metric.
dfcov_add_test(NAME test_message_bus SOURCES test_message_bus.cpp LIBS dfcov_sim LABELS unit)
dfcov_add_test(NAME test_sent_values SOURCES test_sent_values.cpp LIBS dfcov_sim LABELS unit)
dfcov_add_test(NAME test_run_comparison SOURCES test_run_comparison.cpp LIBS dfcov_sim LABELS sim)
dfcov_add_test(NAME test_effective_coverage SOURCES test_effective_coverage.cpp LIBS dfcov_sim LABELS scenario)
# Connectivity: the true λ2 against its closed form, the estimators in the in-process runner.
dfcov_add_test(NAME test_true_connectivity SOURCES test_true_connectivity.cpp LIBS dfcov_sim LABELS unit)
dfcov_add_test(NAME test_connectivity_in_process SOURCES test_connectivity_in_process.cpp LIBS dfcov_sim LABELS scenario)
dfcov_add_test(NAME test_connectivity_scenarios SOURCES test_connectivity_scenarios.cpp LIBS dfcov_sim LABELS scenario)
# Obstacles: the shipped experiments and a randomised campaign sized for CI.
dfcov_add_test(NAME test_obstacle_scenarios SOURCES test_obstacle_scenarios.cpp LIBS dfcov_sim LABELS scenario)
dfcov_add_test(NAME test_obstacle_campaign SOURCES test_obstacle_campaign.cpp LIBS dfcov_sim LABELS scenario)
foreach(t test_deployment_scenarios test_discrete_safety test_run_outputs test_effective_coverage
          test_connectivity_in_process test_connectivity_scenarios test_obstacle_scenarios test_obstacle_campaign)
  target_compile_definitions(${t} PRIVATE DFCOV_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
endforeach()
# dfsim sweep as a user runs it: the program itself, a 2 × 2 sweep, and a misspelt key.
dfcov_add_test(NAME test_sweep SOURCES test_sweep.cpp LIBS dfcov_sim LABELS sim)
target_compile_definitions(test_sweep PRIVATE DFCOV_DFSIM_PATH="$<TARGET_FILE:dfsim>"
  DFCOV_TWO_AGENTS_SCENARIO="${PROJECT_SOURCE_DIR}/tests/scenario_format/data/two_agents.toml")
add_dependencies(test_sweep dfsim)
# Robots with drift on a floor with friction: deployment, safety, energy, a dead robot's coast.
dfcov_add_test(NAME test_drift_scenarios SOURCES test_drift_scenarios.cpp LIBS dfcov_sim LABELS scenario)
target_compile_definitions(test_drift_scenarios PRIVATE DFCOV_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
# The cooperative game on the thesis effective experiment: energies against the gradient law.
dfcov_add_test(NAME test_game_energy SOURCES test_game_energy.cpp LIBS dfcov_sim LABELS scenario)
target_compile_definitions(test_game_energy PRIVATE DFCOV_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
# The thesis experiments by robots with mass against the same team made kinematic.
dfcov_add_test(NAME test_mass_experiments SOURCES test_mass_experiments.cpp LIBS dfcov_sim LABELS scenario)
target_compile_definitions(test_mass_experiments PRIVATE DFCOV_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")

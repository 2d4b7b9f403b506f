# Hardware-in-the-loop style: a cross-built aarch64 dfagent among native agents (docs/cross-build.md).
# Registered in the aarch64 cross build, which has the robot binary and qemu as its emulator;
# the native dfsim and dfagent are the host preset's (build/bin, which scripts/test.sh builds
# first; DFCOV_HIL_HOST_BIN_DIR points elsewhere). Without them the test reports itself skipped.
# The other way round (the host build cross-building dfagent as an ExternalProject) would build
# the whole firmware a second time for aarch64 inside every host build.
# The driver is a host Python script, not a target program: add_test prepends the emulator only
# to targets of this build, so it runs natively and starts qemu for one robot (hil_agent.sh).
if(CMAKE_CROSSCOMPILING AND CMAKE_SYSTEM_PROCESSOR STREQUAL "aarch64" AND TARGET dfagent)
  set(DFCOV_HIL_HOST_BIN_DIR ${PROJECT_SOURCE_DIR}/build/bin CACHE PATH
      "Folder of the native dfsim and dfagent that the HIL test runs the aarch64 dfagent among")
  find_program(DFCOV_HIL_PYTHON python3 NO_CMAKE_FIND_ROOT_PATH REQUIRED)
  string(JOIN " " _dfcov_hil_emulator ${CMAKE_CROSSCOMPILING_EMULATOR})
  # effective_coverage_small: the scenario test_processes_ideal compares with in-process; robot
  # 3 (the unicycle, field-of-view ADF: the most trigonometry) runs emulated. connectivity_static:
  # consensus rounds; robot 2 (inside the chain: its states feed both sides) runs emulated.
  add_test(NAME hil_aarch64_agent
           COMMAND ${DFCOV_HIL_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_hil_aarch64_agent.py
                   --dfsim ${DFCOV_HIL_HOST_BIN_DIR}/dfsim --native-agent ${DFCOV_HIL_HOST_BIN_DIR}/dfagent
                   --target-agent $<TARGET_FILE:dfagent> --emulator "${_dfcov_hil_emulator}"
                   --wrapper ${CMAKE_CURRENT_SOURCE_DIR}/hil_agent.sh
                   --scenario ${PROJECT_SOURCE_DIR}/scenarios/effective_coverage_small.toml --target-id 3
                   --connectivity-scenario ${PROJECT_SOURCE_DIR}/tests/processes/scenarios/connectivity_static.toml
                   --connectivity-target-id 2
                   --work ${CMAKE_CURRENT_BINARY_DIR}/work)
  set_tests_properties(hil_aarch64_agent PROPERTIES
    ENVIRONMENT "${DFCOV_CYCLONEDDS_ENV};PYTHONDONTWRITEBYTECODE=1"
    LABELS "hil;dds;processes" SKIP_RETURN_CODE 77 TIMEOUT 300)
endif()

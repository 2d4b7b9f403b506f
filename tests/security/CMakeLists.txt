# DDS Security tests (docs/security.md). Label `security`.
if(TARGET dfcov_sim_processes AND TARGET dfagent AND TARGET dfmonitor)
  find_package(nlohmann_json REQUIRED)

  # The stranger on the network: plain C, the Cyclone C API and its own copy of the types,
  # generated here from idl/dfcov.idl; it links no dfcov library, so it shares nothing with the
  # product but the wire.
  idlc_generate(TARGET dfsec_intruder_types FILES ${PROJECT_SOURCE_DIR}/idl/dfcov.idl
                DEFAULT_EXTENSIBILITY final)
  add_executable(dfsec_intruder dfsec_intruder.c)
  target_link_libraries(dfsec_intruder PRIVATE dfsec_intruder_types CycloneDDS::ddsc)
  set_target_properties(dfsec_intruder PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin/tests)
  if(NOT MSVC)
    target_compile_options(dfsec_intruder PRIVATE -Wall -Wextra)
    if(DFCOV_WARNINGS_AS_ERRORS)
      target_compile_options(dfsec_intruder PRIVATE -Werror)
    endif()
  endif()

  # Secure process-mode runs with and without the stranger, against a plain run. Also labelled
  # `processes`: like test_processes_ideal it runs dfsim and its dfagents, which the sanitize
  # preset leaves to the host preset.
  dfcov_add_test(NAME test_security_run SOURCES test_security_run.cpp
                 LIBS dfcov_dds_link nlohmann_json::nlohmann_json LABELS security processes)
  set_property(TEST test_security_run APPEND PROPERTY ENVIRONMENT "${DFCOV_CYCLONEDDS_ENV}")
  set_tests_properties(test_security_run PROPERTIES TIMEOUT 600)
  target_include_directories(test_security_run PRIVATE ${PROJECT_SOURCE_DIR}/tests/processes ${PROJECT_SOURCE_DIR}/tests/dds)
  target_compile_definitions(test_security_run PRIVATE
    DFCOV_DFSIM_PATH="$<TARGET_FILE:dfsim>"
    DFCOV_INTRUDER_PATH="$<TARGET_FILE:dfsec_intruder>"
    DFCOV_DFMONITOR_PATH="$<TARGET_FILE:dfmonitor>"
    DFCOV_LOOPBACK_CONFIG="${DFCOV_CYCLONEDDS_CONFIG}"
    DFCOV_MAKE_PKI="${PROJECT_SOURCE_DIR}/scripts/make-test-pki.sh"
    DFCOV_SECURE_CONFIG="${PROJECT_SOURCE_DIR}/config/cyclonedds-secure.xml"
    DFCOV_PROCESS_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/tests/processes/scenarios"
    DFCOV_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
  add_dependencies(test_security_run dfsim dfagent dfmonitor dfsec_intruder)
endif()

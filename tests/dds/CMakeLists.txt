# Tests of the DDS link over Cyclone on the loopback configuration (label dds). Every test
# here runs with CYCLONEDDS_URI pointing at config/cyclonedds-loopback.xml (DFCOV_CYCLONEDDS_ENV
# from idl/CMakeLists.txt) and picks a private domain (dds_test_support.hpp).
if(DFCOV_BUILD_DDS)
  # dfcov_add_dds_test(NAME name SOURCES ... [LIBS ...]): dfcov_add_test + the loopback config.
  function(dfcov_add_dds_test)
    cmake_parse_arguments(T "" "NAME" "SOURCES;LIBS" ${ARGN})
    dfcov_add_test(NAME ${T_NAME} SOURCES ${T_SOURCES} LIBS dfcov_dds_link ${T_LIBS} LABELS dds)
    get_test_property(${T_NAME} ENVIRONMENT _env)
    set_tests_properties(${T_NAME} PROPERTIES ENVIRONMENT "${_env};${DFCOV_CYCLONEDDS_ENV}" TIMEOUT 60)
  endfunction()

  # Every test here also runs cross-built under qemu (aarch64 preset): the messages through the
  # target's libddsc and the generated types, byte for byte, and the link's thread on the target.
  dfcov_add_dds_test(NAME test_dds_link SOURCES test_dds_link.cpp)
  # A sample whose id is not the one its writer's partition binds is dropped (docs/security.md).
  dfcov_add_dds_test(NAME test_dds_partition_binding SOURCES test_dds_partition_binding.cpp)
  # The domain a run or a test takes when none is given (lock files only, no DDS traffic).
  dfcov_add_test(NAME test_domain_claim SOURCES test_domain_claim.cpp LIBS dfcov_dds_link LABELS unit)
  # The reader limits against the controller's map capacity (no DDS).
  dfcov_add_test(NAME test_resource_limits SOURCES test_resource_limits.cpp LIBS dfcov_dds_link dfcov_controller LABELS unit)
  # The rules for two writers of one id, without DDS (header-only logic of the link).
  dfcov_add_test(NAME test_writer_claims SOURCES test_writer_claims.cpp LIBS dfcov_dds_link LABELS unit)

  set(DFCOV_DDS_LOOP_ITERATIONS 5000 CACHE STRING
      "Loop iterations of test_dds_zero_allocation while the loop thread's heap use is counted")
  dfcov_add_dds_test(NAME test_dds_zero_allocation
                     SOURCES test_dds_zero_allocation.cpp thread_counting_allocator.cpp
                             ${PROJECT_SOURCE_DIR}/tests/support/heap_interposer.cpp)
  target_compile_definitions(test_dds_zero_allocation PRIVATE DFCOV_DDS_LOOP_ITERATIONS=${DFCOV_DDS_LOOP_ITERATIONS})

  # Not a test: one-way latency of a pose between two processes (docs/benchmarks.md).
  add_executable(dds_pose_latency dds_pose_latency.cpp)
  target_link_libraries(dds_pose_latency PRIVATE dfcov_dds_link)
  set_target_properties(dds_pose_latency PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
  dfcov_warnings(dds_pose_latency)
endif()

# Unit tests of the restricted controller library (common + firmware/controller) and the proofs
# that its rules hold. Every program here links only the controller library, CMocka and the
# standard library, and touches no files and no threads, so it also runs cross-built under qemu
# (CMAKE_CROSSCOMPILING_EMULATOR).

dfcov_add_test(NAME test_adf_gradients SOURCES test_adf_gradients.cpp LIBS dfcov_controller LABELS unit)
dfcov_add_test(NAME test_coverage_term SOURCES test_coverage_term.cpp LIBS dfcov_controller LABELS unit)
dfcov_add_test(NAME test_adf_raster SOURCES test_adf_raster.cpp LIBS dfcov_controller LABELS unit)
dfcov_add_test(NAME test_descent_bound SOURCES test_descent_bound.cpp LIBS dfcov_controller LABELS unit)
dfcov_add_test(NAME test_adf_distance_bound SOURCES test_adf_distance_bound.cpp LIBS dfcov_controller LABELS unit)
dfcov_add_test(NAME test_work_area SOURCES test_work_area.cpp LIBS dfcov_controller LABELS unit)
dfcov_add_test(NAME test_collision_term SOURCES test_collision_term.cpp LIBS dfcov_controller LABELS unit)
dfcov_add_test(NAME test_input_mapping SOURCES test_input_mapping.cpp LIBS dfcov_controller LABELS unit)
dfcov_add_test(NAME test_step_guard SOURCES test_step_guard.cpp LIBS dfcov_controller LABELS unit)
dfcov_add_test(NAME test_motion_model SOURCES test_motion_model.cpp LIBS dfcov_controller LABELS unit)
dfcov_add_test(NAME test_second_order SOURCES test_second_order.cpp LIBS dfcov_controller LABELS unit)
dfcov_add_test(NAME test_braking_guard SOURCES test_braking_guard.cpp LIBS dfcov_controller LABELS unit)
dfcov_add_test(NAME test_resource_weights SOURCES test_resource_weights.cpp LIBS dfcov_controller LABELS unit)
dfcov_add_test(NAME test_agent_controller SOURCES test_agent_controller.cpp LIBS dfcov_controller LABELS unit)
dfcov_add_test(NAME test_coverage_estimate SOURCES test_coverage_estimate.cpp LIBS dfcov_controller LABELS unit)
dfcov_add_test(NAME test_coverage_tile SOURCES test_coverage_tile.cpp LIBS dfcov_controller LABELS unit)
dfcov_add_test(NAME test_grid_window SOURCES test_grid_window.cpp LIBS dfcov_controller LABELS unit)
dfcov_add_test(NAME test_switching_policy SOURCES test_switching_policy.cpp LIBS dfcov_controller LABELS unit)
dfcov_add_test(NAME test_waypoint_term SOURCES test_waypoint_term.cpp LIBS dfcov_controller LABELS unit)
dfcov_add_test(NAME test_effective_tick SOURCES test_effective_tick.cpp LIBS dfcov_controller LABELS unit)
dfcov_add_test(NAME test_stall_switch SOURCES test_stall_switch.cpp LIBS dfcov_controller LABELS unit)
dfcov_add_test(NAME test_obstacle_term SOURCES test_obstacle_term.cpp LIBS dfcov_controller LABELS unit)
dfcov_add_test(NAME test_obstacle_memory SOURCES test_obstacle_memory.cpp LIBS dfcov_controller LABELS unit)
dfcov_add_test(NAME test_connectivity SOURCES test_connectivity.cpp LIBS dfcov_controller LABELS unit)

# Zero heap use in the run phase. The test replaces the process's allocation functions, so it
# is its own program. DFCOV_ZERO_ALLOC_STEPS counts team steps of 8 agent ticks each: 10,000
# steps (80,000 ticks) natively; under qemu (~30× slower) and the sanitizers (which own malloc
# and only observe it) fewer, since the native run is the proof.
if(CMAKE_CROSSCOMPILING)
  set(_dfcov_zero_alloc_default 256)
elseif(CMAKE_CXX_FLAGS MATCHES "sanitize=address")
  set(_dfcov_zero_alloc_default 1250)
else()
  set(_dfcov_zero_alloc_default 10000)
endif()
set(DFCOV_ZERO_ALLOC_STEPS ${_dfcov_zero_alloc_default} CACHE STRING
    "Team steps (8 agent ticks each) run by test_zero_allocation while the heap is watched")
dfcov_add_test(NAME test_zero_allocation SOURCES test_zero_allocation.cpp counting_allocator.cpp
               ${PROJECT_SOURCE_DIR}/tests/support/heap_interposer.cpp
               LIBS dfcov_controller LABELS unit)
target_compile_definitions(test_zero_allocation PRIVATE DFCOV_ZERO_ALLOC_STEPS=${DFCOV_ZERO_ALLOC_STEPS})
# Its time-varying case (5 agents on a 100 m × 100 m map, effective then persistent coverage,
# with every sample, claim and tile exchanged): team steps of 5 ticks each, scaled the same way.
if(CMAKE_CROSSCOMPILING)
  set(_dfcov_zero_alloc_tv_default 128)
elseif(CMAKE_CXX_FLAGS MATCHES "sanitize=address")
  set(_dfcov_zero_alloc_tv_default 500)
else()
  set(_dfcov_zero_alloc_tv_default 2000)
endif()
set(DFCOV_ZERO_ALLOC_TV_STEPS ${_dfcov_zero_alloc_tv_default} CACHE STRING
    "Team steps (5 agent ticks each) of test_zero_allocation's time-varying case")
target_compile_definitions(test_zero_allocation PRIVATE DFCOV_ZERO_ALLOC_TV_STEPS=${DFCOV_ZERO_ALLOC_TV_STEPS})

# Link-level proof of the restricted rules: nothing in the two libraries may need a symbol
# outside libm, memcpy/memmove/memset and the libraries themselves (check_symbols.sh). An
# instrumented build (-fsanitize=...) also references the sanitizer runtime, which is allowed
# there and only there.
set(_dfcov_symbol_check_options "")
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize=")
  set(_dfcov_symbol_check_options --allow-sanitizer-runtime)
endif()
add_test(NAME check_controller_symbols
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/check_symbols.sh ${_dfcov_symbol_check_options} ${CMAKE_NM}
                 $<TARGET_FILE:dfcov_controller> $<TARGET_FILE:dfcov_common>)
set_tests_properties(check_controller_symbols PROPERTIES LABELS "unit;rules")

# The check must be able to fail: a two-object library that calls malloc/free (and uses a
# symbol of its other object, which is allowed) is rejected, for the right reason.
add_library(dfcov_symbol_check_fixture STATIC symbol_check_fixture/helper.cpp
                                              symbol_check_fixture/allocates.cpp)
add_test(NAME check_symbols_detects_malloc
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/check_symbols.sh ${_dfcov_symbol_check_options} ${CMAKE_NM}
                 $<TARGET_FILE:dfcov_symbol_check_fixture>)
set_tests_properties(check_symbols_detects_malloc PROPERTIES WILL_FAIL TRUE LABELS "unit;rules")
add_test(NAME check_symbols_names_the_offenders
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/check_symbols.sh ${_dfcov_symbol_check_options} ${CMAKE_NM}
                 $<TARGET_FILE:dfcov_symbol_check_fixture>)
set_tests_properties(check_symbols_names_the_offenders PROPERTIES
                     PASS_REGULAR_EXPRESSION "offender: malloc .*offender: free |offender: free .*offender: malloc "
                     FAIL_REGULAR_EXPRESSION "offender: [^ ]*dfcov_fixture_helper"
                     LABELS "unit;rules")
dfcov_add_test(NAME test_odrive_can SOURCES test_odrive_can.cpp LIBS dfcov_common LABELS unit)
dfcov_add_test(NAME test_time_base SOURCES test_time_base.cpp LIBS dfcov_common LABELS unit)
dfcov_add_test(NAME test_can_bus_core SOURCES test_can_bus_core.cpp LIBS dfcov_can_core LABELS unit)

# The CAN bus core is restricted too.
add_test(NAME check_can_core_symbols
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/check_symbols.sh ${_dfcov_symbol_check_options} ${CMAKE_NM}
                 $<TARGET_FILE:dfcov_can_core> $<TARGET_FILE:dfcov_common>)
set_tests_properties(check_can_core_symbols PROPERTIES LABELS "unit;rules")

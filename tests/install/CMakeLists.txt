# cmake --install and the exported package, as an integrator meets them (docs/install.md): host
# builds only (a cross build's consumer would need the target's toolchain and emulator).
if(NOT CMAKE_CROSSCOMPILING)
  string(REPLACE ";" "," programs "${DFCOV_INSTALLED_PROGRAMS}")
  add_test(NAME install_and_consume
           COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR} -DWORK_DIR=${CMAKE_BINARY_DIR}/install-test
                   -DCONSUMER_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer -DPROGRAMS=${programs}
                   -DCXX=${CMAKE_CXX_COMPILER}
                   "-DCXX_FLAGS=${CMAKE_CXX_FLAGS}" "-DLINK_FLAGS=${CMAKE_EXE_LINKER_FLAGS}"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/install_and_consume.cmake)
  set_tests_properties(install_and_consume PROPERTIES LABELS unit TIMEOUT 300)
endif()

# cmake -DBUILD_DIR=... -DWORK_DIR=... -DCONSUMER_DIR=... -DPROGRAMS=a,b -DCXX=... -DCXX_FLAGS=...
#       -DLINK_FLAGS=...
#       -P install_and_consume.cmake
# Installs the build into a fresh prefix, then configures, builds and runs a project that
# finds dfcov there (find_package) and uses its imported targets.
file(REMOVE_RECURSE ${WORK_DIR})
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    string(REPLACE ";" " " shown "${ARGN}")
    message(FATAL_ERROR "failed (${rc}): ${shown}")
  endif()
endfunction()
run(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${WORK_DIR}/prefix)
string(REPLACE "," ";" programs "${PROGRAMS}")
list(TRANSFORM programs PREPEND bin/)
foreach(expected lib/cmake/dfcov/dfcovConfig.cmake lib/cmake/dfcov/dfcovConfigVersion.cmake
                 include/dfcov/controller/agent_controller.hpp ${programs})
  if(NOT EXISTS ${WORK_DIR}/prefix/${expected})
    message(FATAL_ERROR "not installed: ${expected}")
  endif()
endforeach()
run(${CMAKE_COMMAND} -S ${CONSUMER_DIR} -B ${WORK_DIR}/consumer -G Ninja -DCMAKE_BUILD_TYPE=Release
    -DCMAKE_PREFIX_PATH=${WORK_DIR}/prefix -DCMAKE_CXX_COMPILER=${CXX} "-DCMAKE_CXX_FLAGS=${CXX_FLAGS}"
    "-DCMAKE_EXE_LINKER_FLAGS=${LINK_FLAGS}")
run(${CMAKE_COMMAND} --build ${WORK_DIR}/consumer)
run(${WORK_DIR}/consumer/consumer)
# A project that needs another minor version must be refused: the version file is part of the
# package.
execute_process(COMMAND ${CMAKE_COMMAND} -S ${CONSUMER_DIR} -B ${WORK_DIR}/consumer-future -G Ninja
                        -DCMAKE_PREFIX_PATH=${WORK_DIR}/prefix -DCMAKE_CXX_COMPILER=${CXX}
                        -DDFCOV_CONSUMER_WANTS=99.0
                RESULT_VARIABLE rc OUTPUT_QUIET ERROR_QUIET)
if(rc EQUAL 0)
  message(FATAL_ERROR "find_package(dfcov 99.0) accepted the installed 0.x package")
endif()
message(STATUS "installed, found, built and ran the consumer")

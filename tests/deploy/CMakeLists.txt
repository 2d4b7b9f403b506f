# The deployment kit (deploy/, docs/deployment.md) stays true to the code: every example agent
# file loads, the fleet's Cyclone file is well-formed and says what the docs promise, and the
# systemd unit has the keys the agent relies on.
if(TARGET dfcov_agent_file)
  dfcov_add_test(NAME test_deploy_robot_files SOURCES test_deploy_robot_files.cpp
                 LIBS dfcov_agent_file LABELS unit)
  target_compile_definitions(test_deploy_robot_files PRIVATE
                             DFCOV_DEPLOY_ROBOTS_DIR="${PROJECT_SOURCE_DIR}/deploy/robots")
endif()
# Text files only, the same in every build: checked once, by the host build's Python.
if(NOT CMAKE_CROSSCOMPILING)
  find_program(DFCOV_DEPLOY_PYTHON python3)
  if(DFCOV_DEPLOY_PYTHON)
    add_test(NAME deploy_kit_files
             COMMAND ${DFCOV_DEPLOY_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_deploy_kit.py ${PROJECT_SOURCE_DIR}/deploy)
    set_tests_properties(deploy_kit_files PROPERTIES ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1" LABELS unit)
  endif()
endif()

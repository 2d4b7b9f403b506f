# The Python module `dfcov` (docs/python.md): the scenario loader and the in-process runner of
# dfsim, with the run's logs handed over as NumPy arrays. The module only converts between
# Python and the C++ types; every scenario rule and every simulation step stays in host_sim/.

# The module hands its arrays over through NumPy, so it is built for an interpreter that has
# it: -DPython3_EXECUTABLE=... if given, else the first of python3 on PATH and /usr/bin/python3
# that imports numpy (as scripts/bench-baseline.sh picks; a pyenv or venv python3 first on PATH
# often lacks it while Debian's has python3-numpy).
if(NOT Python3_EXECUTABLE)
  find_program(_dfcov_path_python3 python3)
  foreach(_candidate ${_dfcov_path_python3} /usr/bin/python3)
    execute_process(COMMAND ${_candidate} -c "import numpy" RESULT_VARIABLE _no_numpy OUTPUT_QUIET ERROR_QUIET)
    if(_no_numpy EQUAL 0)
      set(Python3_EXECUTABLE ${_candidate} CACHE FILEPATH "The Python the module dfcov is built for")
      break()
    endif()
  endforeach()
  if(NOT Python3_EXECUTABLE)
    message(FATAL_ERROR
      "The Python module dfcov needs NumPy, and neither python3 on PATH nor /usr/bin/python3 has it: "
      "run scripts/install-deps.sh (python3-numpy), give -DPython3_EXECUTABLE=..., "
      "or configure with -DDFCOV_BUILD_PYTHON=OFF to build without the module.")
  endif()
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG)
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  # Asked for (DFCOV_BUILD_PYTHON is ON) but not buildable: say so instead of skipping it.
  message(FATAL_ERROR
    "The Python module dfcov needs pybind11-dev and python3-dev: run scripts/install-deps.sh, "
    "or configure with -DDFCOV_BUILD_PYTHON=OFF to build without it.")
endif()

pybind11_add_module(dfcov_python
  module.cpp
  scenario_loading.cpp
  result_arrays.cpp
  summary_dict.cpp
  run_binding.cpp
)
# `import dfcov` finds the module by its file name, so the target's name cannot be the module's.
set_target_properties(dfcov_python PROPERTIES
  OUTPUT_NAME dfcov
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python
  # The interpreter the module was built for, for its test (tests/python/).
  DFCOV_PYTHON_EXECUTABLE ${Python3_EXECUTABLE})
target_include_directories(dfcov_python PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dfcov_python PRIVATE dfcov_sim)
# pybind11's and Python's headers come through imported targets, hence as SYSTEM includes:
# the project's strict warnings apply to our files only.
dfcov_warnings(dfcov_python)
# GCC 12 reports "potential null pointer dereference" inside libstdc++ containers once
# pybind11's own bookkeeping (detail/class.h, clear_patients) is inlined into our files: a
# middle-end warning about pybind11's code, which the SYSTEM include cannot silence. Every other
# warning stays an error here.
target_compile_options(dfcov_python PRIVATE -Wno-null-dereference)

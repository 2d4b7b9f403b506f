# The Python module against the real dfsim program (test_binding.py). It runs under the
# interpreter the module was built for, with the module's folder on PYTHONPATH.
add_test(NAME python_binding
         COMMAND $<TARGET_PROPERTY:dfcov_python,DFCOV_PYTHON_EXECUTABLE> ${CMAKE_CURRENT_SOURCE_DIR}/test_binding.py
                 $<TARGET_FILE:dfsim> ${CMAKE_CURRENT_BINARY_DIR}/work)
set_tests_properties(python_binding PROPERTIES
  ENVIRONMENT "PYTHONPATH=$<TARGET_FILE_DIR:dfcov_python>;PYTHONDONTWRITEBYTECODE=1"
  LABELS "unit;python")

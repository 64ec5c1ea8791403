# pytest suites of the Python module, one ctest per file (Debian's
# python3-pytest). Exit code 5 (no tests collected: a wrong path or a
# renamed file) is a failure like any other non-zero code, never a skip.
set(TAYLORC_PYTEST_ENV
  PYTHONPATH=${TAYLORC_PYTHON_DIR}
  TAYLORC_EXE=$<TARGET_FILE:taylorc>
  REENTRY_EXE=$<TARGET_FILE:reentry>
  TAYLORC_MODELS_DIR=${PROJECT_SOURCE_DIR}/models
  TAYLORC_CACHE=off
  MPLBACKEND=Agg
  PYTHONDONTWRITEBYTECODE=1)
foreach(suite model integrator events_tables errors cli reentry montecarlo example)
  add_test(NAME python_${suite}
    COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/test_${suite}.py)
  set_tests_properties(python_${suite} PROPERTIES ENVIRONMENT "${TAYLORC_PYTEST_ENV}" LABELS python)
endforeach()
# The installed package (staging install, examples/CMakeLists.txt) imports
# and finds its models without the build tree.
add_test(NAME python_installed
  COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/test_installed.py)
set_tests_properties(python_installed PROPERTIES
  ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/staging/${TAYLORC_PYTHON_INSTALL_DIR};TAYLORC_CACHE=off;PYTHONDONTWRITEBYTECODE=1;TAYLORC_STAGING=${PROJECT_BINARY_DIR}/staging"
  FIXTURES_REQUIRED taylorc_staging LABELS "python;package")

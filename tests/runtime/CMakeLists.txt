# runtime tests: the integrator against hand-written kernels (tests/support/).
add_executable(runtime_tests
  test_step_control.cpp
  test_integrator_basics.cpp
  test_integrator_kepler.cpp
  test_dense_output.cpp
  test_extended_precision.cpp
  test_no_allocation.cpp
)
target_link_libraries(runtime_tests PRIVATE runtime GTest::gtest_main)
taylorc_warnings(runtime_tests)
taylorc_test_pch(runtime_tests <gtest/gtest.h> <cmath> ${PROJECT_SOURCE_DIR}/tests/support/integrator_fixtures.hpp ${PROJECT_SOURCE_DIR}/runtime/integrator/taylor_integrator.hpp)
gtest_discover_tests(runtime_tests DISCOVERY_TIMEOUT 30)

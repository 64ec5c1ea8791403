# Sensitivities (compiler/sensitivity, runtime/discontinuity/saltation):
# against matrix exponentials, closed forms and central differences of
# high-precision flights.
add_executable(sensitivity_tests
  request_test.cpp
  linear_test.cpp
  kepler_test.cpp
  jump_test.cpp
)
target_link_libraries(sensitivity_tests PRIVATE compiler runtime Eigen3::Eigen GTest::gtest_main)
taylorc_warnings(sensitivity_tests)
gtest_discover_tests(sensitivity_tests DISCOVERY_TIMEOUT 60)

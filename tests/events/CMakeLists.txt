# Event root finders (runtime/events).
add_executable(test_events
  test_polynomial.cpp
  test_poly_roots.cpp
  test_paper_finders.cpp
)
target_link_libraries(test_events PRIVATE runtime GTest::gtest_main)
taylorc_warnings(test_events)
taylorc_test_pch(test_events <gtest/gtest.h> <cmath> <vector> polynomial_builders.hpp)
gtest_discover_tests(test_events)

# RK tests: the RKF5(6) tableau, orders, adaptive Kepler runs, the G-stop
# and non-G-stop variants on discontinuous models, the odeint baselines
# (with model events: test_odeint_events).
add_executable(rk_tests
  test_tableau.cpp
  test_order.cpp
  test_kepler.cpp
  test_basics.cpp
  test_discontinuous.cpp
  test_events.cpp
  test_no_allocation.cpp
  test_horus.cpp
  test_odeint_events.cpp
  test_layer.cpp
  test_event_jumps.cpp
)
target_link_libraries(rk_tests PRIVATE compiler runtime models Boost::boost GTest::gtest_main)
target_compile_definitions(rk_tests PRIVATE TAYLORC_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
taylorc_warnings(rk_tests)
taylorc_test_pch(rk_tests <gtest/gtest.h> <cmath> <cstdio> rk_support.hpp ${PROJECT_SOURCE_DIR}/runtime/rk/rkf_integrator.hpp)
gtest_discover_tests(rk_tests DISCOVERY_TIMEOUT 60)

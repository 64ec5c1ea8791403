# G-stop: the event engine through the integrator, on models compiled by the
# front end and run by the interpreter, against closed forms.
add_executable(gstop_tests
  test_ball.cpp
  test_piecewise.cpp
  test_function_control.cpp
  test_tables.cpp
  test_pathological.cpp
  test_finders.cpp
  test_no_allocation.cpp
)
target_link_libraries(gstop_tests PRIVATE compiler runtime GTest::gtest_main)
taylorc_warnings(gstop_tests)
taylorc_test_pch(gstop_tests <gtest/gtest.h> <cmath> gstop_support.hpp)
gtest_discover_tests(gstop_tests DISCOVERY_TIMEOUT 60)

# The CLI: --spline/--pchip/--table, --no-gstop, the JSON report.
add_test(NAME gstop_cli
         COMMAND ${CMAKE_COMMAND} -DTAYLORC=$<TARGET_FILE:taylorc> -DMODEL=${PROJECT_SOURCE_DIR}/models/ball.ode
                 -DDATA=${CMAKE_CURRENT_SOURCE_DIR}/data -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.cmake)

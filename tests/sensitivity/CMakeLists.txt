# Sensitivities (compiler/sensitivity, runtime/discontinuity/saltation):
# against matrix exponentials, closed forms and central differences of
# high-precision flights; every backend against the interpreter.
taylorc_add_model(sens_model_ball ${PROJECT_SOURCE_DIR}/models/ball.ode WRT "h,v,g,c")
add_executable(sensitivity_tests
  request_test.cpp
  linear_test.cpp
  kepler_test.cpp
  jump_test.cpp
  discontinuous_test.cpp
  horus_test.cpp
  knot_test.cpp
  backends_test.cpp
)
target_link_libraries(sensitivity_tests PRIVATE compiler compiler_llvm sens_model_ball runtime Eigen3::Eigen
                                                GTest::gtest_main)
target_compile_definitions(sensitivity_tests PRIVATE TAYLORC_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
taylorc_warnings(sensitivity_tests)
taylorc_test_pch(sensitivity_tests <gtest/gtest.h> sensitivity_support.hpp)
gtest_discover_tests(sensitivity_tests DISCOVERY_TIMEOUT 60)

# The CLI: taylorc run --wrt --json, and its errors.
add_test(NAME sensitivity_cli
         COMMAND ${CMAKE_COMMAND} -DTAYLORC=$<TARGET_FILE:taylorc> -DMODEL=${CMAKE_CURRENT_SOURCE_DIR}/data/ball_apex.ode
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.cmake)

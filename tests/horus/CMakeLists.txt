# The HORUS models (models/horus.ode, models/horus_wind.ode,
# models/horus_cartesian.ode and the shared parts in models/horus/) evaluated
# through the interpreter against independent evaluations of horus-model.md;
# the Cartesian model's generated C++ kernel flown against horus.ode; the
# generated kernels against the interpreter.
add_executable(horus_tests
  test_atmosphere.cpp
  test_aerodynamics.cpp
  test_earth_guidance.cpp
  test_controls.cpp
  test_wind.cpp
  test_structure.cpp
  test_trajectory.cpp
  test_cartesian.cpp
  test_generated_kernels.cpp
)
target_link_libraries(horus_tests PRIVATE compiler runtime model_horus_cartesian model_horus model_horus_wind GTest::gtest_main)
target_compile_definitions(horus_tests PRIVATE TAYLORC_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
taylorc_warnings(horus_tests)
taylorc_test_pch(horus_tests <gtest/gtest.h> <cmath> horus_eval.hpp)
gtest_discover_tests(horus_tests DISCOVERY_TIMEOUT 60)

add_executable(compiler_tests
  jet_oracle_test.cpp
  decomposition_test.cpp
  cpp_backend_test.cpp
  kepler_generated_test.cpp
  batch_jet_test.cpp
  lin_comb_test.cpp
  fused_sums_test.cpp
  pow_by_root_test.cpp
)
target_link_libraries(compiler_tests PRIVATE compiler models GTest::gtest_main)
target_compile_definitions(compiler_tests PRIVATE TAYLORC_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
taylorc_warnings(compiler_tests)
taylorc_test_pch(compiler_tests <gtest/gtest.h> <cmath> ${PROJECT_SOURCE_DIR}/compiler/check/load.hpp)
gtest_discover_tests(compiler_tests DISCOVERY_TIMEOUT 60)

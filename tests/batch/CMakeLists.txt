# Batch mode (issue 12): the batch integrator against the scalar one.
add_executable(batch_tests
  test_batch_integrator.cpp
)
target_link_libraries(batch_tests PRIVATE compiler runtime GTest::gtest_main)
target_compile_definitions(batch_tests PRIVATE TAYLORC_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
taylorc_warnings(batch_tests)
gtest_discover_tests(batch_tests DISCOVERY_TIMEOUT 60)

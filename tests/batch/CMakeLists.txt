# Batch mode (issue 12): the batch integrator against the scalar one.
add_executable(batch_tests
  test_batch_integrator.cpp
)
target_link_libraries(batch_tests PRIVATE compiler runtime GTest::gtest_main)
target_compile_definitions(batch_tests PRIVATE TAYLORC_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
taylorc_warnings(batch_tests)
gtest_discover_tests(batch_tests DISCOVERY_TIMEOUT 60)

# The JIT's batch kernels against the batch interpreter.
add_executable(batch_jit_tests
  test_batch_jit.cpp
)
target_link_libraries(batch_jit_tests PRIVATE compiler_llvm runtime GTest::gtest_main)
target_compile_definitions(batch_jit_tests PRIVATE TAYLORC_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
taylorc_warnings(batch_jit_tests)
gtest_discover_tests(batch_jit_tests DISCOVERY_TIMEOUT 60)

# reentry montecarlo --batch: the same rows as the scalar campaign.
add_executable(batch_campaign_tests
  test_campaign_batch.cpp
)
target_link_libraries(batch_campaign_tests PRIVATE reentry_lib GTest::gtest_main)
taylorc_warnings(batch_campaign_tests)
gtest_discover_tests(batch_campaign_tests DISCOVERY_TIMEOUT 60)

# Batch mode (issue 12): one test executable per source, each against the
# scalar path: the batch integrator, the JIT's batch kernels against the
# batch interpreter, and `reentry montecarlo --batch` against the scalar rows.
function(taylorc_batch_test name source)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE ${ARGN} GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE TAYLORC_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
  taylorc_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

taylorc_batch_test(batch_tests test_batch_integrator.cpp compiler runtime)
taylorc_batch_test(batch_jit_tests test_batch_jit.cpp compiler_llvm runtime)
taylorc_batch_test(batch_campaign_tests test_campaign_batch.cpp reentry_lib)
# The batch kernels' memory and disk caches, in the JIT tests' executable.
target_sources(batch_jit_tests PRIVATE test_batch_cache.cpp)
# The generated C++ batch kernels (models/CMakeLists.txt: BATCH 2 4 8).
taylorc_batch_test(batch_cpp_tests test_batch_cpp.cpp compiler runtime model_kepler model_ball model_functions)

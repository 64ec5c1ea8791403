# LLVM backend tests: the JIT against the interpreter, caches, threads, API.
add_executable(llvm_tests
  jit_vs_interpreter_test.cpp
  runtime_inputs_test.cpp
  large_model_test.cpp
  disk_cache_test.cpp
  cache_trust_test.cpp
  cache_degrade_test.cpp
  cache_eviction_test.cpp
  cache_concurrency_test.cpp
  threads_test.cpp
  api_test.cpp
  branch_guard_test.cpp
  random_expression_test.cpp
)
target_link_libraries(llvm_tests PRIVATE compiler_llvm GTest::gtest_main Threads::Threads)
target_compile_definitions(llvm_tests PRIVATE TAYLORC_MODELS_DIR="${PROJECT_SOURCE_DIR}/models"
                                               TAYLORC_EXE="$<TARGET_FILE:taylorc>")
add_dependencies(llvm_tests taylorc)  # the cache tests run several taylorc processes at once
taylorc_warnings(llvm_tests)
taylorc_test_pch(llvm_tests <gtest/gtest.h> jit_test_support.hpp ${PROJECT_SOURCE_DIR}/compiler/check/load.hpp ${PROJECT_SOURCE_DIR}/compiler/backend/interp/interpreter.hpp)
gtest_discover_tests(llvm_tests DISCOVERY_TIMEOUT 60)

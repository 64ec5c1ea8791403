# LLVM backend tests: the JIT against the interpreter, caches, threads, API.
add_executable(llvm_tests
  jit_vs_interpreter_test.cpp
  runtime_inputs_test.cpp
  large_model_test.cpp
  disk_cache_test.cpp
  threads_test.cpp
  api_test.cpp
  branch_guard_test.cpp
)
target_link_libraries(llvm_tests PRIVATE compiler_llvm GTest::gtest_main Threads::Threads)
target_compile_definitions(llvm_tests PRIVATE TAYLORC_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
taylorc_warnings(llvm_tests)
gtest_discover_tests(llvm_tests DISCOVERY_TIMEOUT 60)

# libFuzzer targets (-DTAYLORC_FUZZ=ON, clang; `make fuzz`, docs/hardening.md).
# Every library is already compiled with -fsanitize=fuzzer-no-link (coverage);
# the targets add libFuzzer's main. With TAYLORC_SANITIZE they run under
# ASan/UBSan too, which is how `make fuzz` builds them.
function(taylorc_fuzz_target name)
  add_executable(${name} ${name}.cpp)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE TAYLORC_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${name} PRIVATE ${ARGN})
  taylorc_warnings(${name})
  list(APPEND TAYLORC_FUZZ_TARGETS ${name})
  set(TAYLORC_FUZZ_TARGETS ${TAYLORC_FUZZ_TARGETS} PARENT_SCOPE)
endfunction()

# tests/llvm/jit_test_support.hpp (tapes, inputs, comparisons) includes gtest.h.
taylorc_fuzz_target(fuzz_frontend compiler GTest::gtest)
# fuzz_csv reads with the reentry app's CSV and wind code only: its two
# sources, not reentry_lib (whose generated HORUS kernels and campaigns would
# triple the fuzz leg's build under the sanitizers).
taylorc_fuzz_target(fuzz_csv runtime)
target_sources(fuzz_csv PRIVATE ${PROJECT_SOURCE_DIR}/apps/reentry/csv.cpp ${PROJECT_SOURCE_DIR}/apps/reentry/wind.cpp)
set_source_files_properties(${PROJECT_SOURCE_DIR}/apps/reentry/wind.cpp TARGET_DIRECTORY fuzz_csv
                            PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")
taylorc_fuzz_target(fuzz_disk_cache compiler_llvm)
taylorc_fuzz_target(fuzz_expressions compiler compiler_llvm GTest::gtest)
add_custom_target(fuzz_targets DEPENDS ${TAYLORC_FUZZ_TARGETS})

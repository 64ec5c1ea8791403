# -DTAYLORC_SANITIZE=address,undefined: every target of this build compiled
# and linked with those sanitizers (`make check-sanitize`, docs/hardening.md).
# A report aborts the test that caused it (no recovery), so ctest fails.
# Code the JIT generates at run time is not instrumented (LLVM emits it
# without sanitizer passes), nor are the shared libLLVM and the system
# libraries: their memory is checked where our code touches it.
#
# -DTAYLORC_FUZZ=ON (clang only): coverage instrumentation for libFuzzer on
# every target and the fuzz targets in fuzz/ (`make fuzz`).
set(TAYLORC_SANITIZE "" CACHE STRING "Sanitizers for every target, comma-separated (address,undefined); empty: none")
option(TAYLORC_FUZZ "Build the libFuzzer targets in fuzz/ (clang)" OFF)

if(TAYLORC_SANITIZE)
  set(TAYLORC_SANITIZE_FLAGS -fsanitize=${TAYLORC_SANITIZE} -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_compile_options(${TAYLORC_SANITIZE_FLAGS})
  add_link_options(${TAYLORC_SANITIZE_FLAGS})
  message(STATUS "taylorc: sanitizers ${TAYLORC_SANITIZE}")
endif()

if(TAYLORC_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "TAYLORC_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++-19")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

# Exclusions for compiler_llvm, the code that includes LLVM's headers and
# calls the JIT's machine code:
#  - UBSan's vptr check reads the type information of every polymorphic
#    object it sees; LLVM's classes have none (LLVM is built with -fno-rtti);
#  - clang's function check reads a signature word just before the callee of
#    every indirect call; JIT-generated functions have none (found by
#    fuzz_expressions: a kernel at the start of a page made the check read
#    the unmapped page before it, SEGV).
function(taylorc_sanitizer_exclusions_for_jit target)
  if(TAYLORC_SANITIZE MATCHES "undefined|vptr")
    target_compile_options(${target} PRIVATE -fno-sanitize=vptr)
  endif()
  if(TAYLORC_SANITIZE MATCHES "undefined|function" AND CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    target_compile_options(${target} PRIVATE -fno-sanitize=function)
  endif()
endfunction()

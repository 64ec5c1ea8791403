# compiler_llvm: the LLVM backend (IR emission, O3, ORC JIT, kernel cache).
# A separate target so that nothing else needs LLVM. Links the shared
# libLLVM-19 (fast to link); its headers are SYSTEM (their warnings are not ours).
# LLVM only declares itself compatible with an exact major.minor.
find_package(LLVM 19.1 REQUIRED CONFIG PATHS /usr/lib/llvm-19/lib/cmake/llvm NO_DEFAULT_PATH)

add_library(compiler_llvm
  jit_options.cpp
  model_inputs.cpp
  # Decomposition -> IR
  ir_types.cpp
  math_functions.cpp
  emit_common.cpp
  unrolled_emitter.cpp
  compact_plan.cpp
  compact_emitter.cpp
  batch_emitter.cpp
  batch_unrolled.cpp
  ir_emitter.cpp
  # IR -> machine code
  host_target.cpp
  optimizer.cpp
  codegen.cpp
  object_compiler.cpp
  jit.cpp
  jit_kernel.cpp
  # caches and API
  cache_key.cpp
  cache_directory.cpp
  disk_cache.cpp
  kernel_cache.cpp
  jit_api.cpp
  batch_jit.cpp
)
target_include_directories(compiler_llvm SYSTEM PRIVATE ${LLVM_INCLUDE_DIRS})
separate_arguments(TAYLORC_LLVM_DEFINITIONS NATIVE_COMMAND "${LLVM_DEFINITIONS}")
target_compile_definitions(compiler_llvm PRIVATE ${TAYLORC_LLVM_DEFINITIONS})
target_link_libraries(compiler_llvm PUBLIC compiler PRIVATE LLVM)
taylorc_warnings(compiler_llvm)
taylorc_sanitizer_exclusions_for_jit(compiler_llvm)
add_library(taylorc::jit ALIAS compiler_llvm)
# For the installed package's find_dependency(LLVM) (cmake/Package.cmake).
set(TAYLORC_LLVM_VERSION "${LLVM_VERSION_MAJOR}.${LLVM_VERSION_MINOR}" CACHE INTERNAL "")

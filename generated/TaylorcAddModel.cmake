# taylorc_add_model(<target> <model.ode> [DEPENDS <imported.ode>...] [UNROLL_ORDERS <K>...]
#                   [FIXED_ORDERS <K>...] [JETS_OPT <O1|O2|O3>] [WRT <list>] [BATCH <W>...]
#                   [NATIVE])
#
# Generates the model's C++ kernel at build time with `taylorc emit-cpp` into
# ${CMAKE_BINARY_DIR}/generated/<target>/<stem>.{hpp,cpp} (<stem> is the file
# name without .ode) and builds it as a static library <target>. Consumers
# `#include "<target>/<stem>.hpp"` and call
# taylorc::generated::<model name>::make_kernel<T>(). UNROLL_ORDERS: orders
# for which the double kernel is printed as straight-line code (fast; the
# code grows with rows x order^2, so for small models; a model of 100 rows or
# more gets one function per order, and where rows x (order+1)^2 > 80,000
# its long sums are loops with constant bounds). FIXED_ORDERS: orders
# for which the double kernel's loop form is compiled with the order as a
# compile-time constant (constant row offsets; one more instantiation of the
# loop form each, so for the usual orders of big models).
#
# Flags of the kernel library: -O3 (also in RelWithDebInfo/MinSizeRel
# builds), -fno-math-errno (sqrt and friends inline, no errno),
# -ffp-contract=off: the compiler fuses nothing on its own, so the kernel
# stays bit-identical to the interpreter and the JIT (the recurrences' sums
# of products are explicit fused multiply-adds, math::mul_add = std::fma, in
# every backend), and (GCC) -fno-tree-slp-vectorize. No -ffast-math. NATIVE
# (or the cache option TAYLORC_NATIVE_KERNELS for every model) adds
# -march=native: only for programs that run on the machine that builds them
# (this tree's own models/ use it unless TAYLORC_PORTABLE_KERNELS=ON). Without
# it (no -mfma) std::fma is a call to the C library's fma: the same numbers,
# ~2x slower jets on x86-64; add -mfma (or NATIVE) where every target CPU has
# FMA (x86-64-v3).
# JETS_OPT O1: the optimisation level of the straight-line jets (the
# translation unit <stem>_jets.cpp, compiled apart from the loop forms):
# straight-line code needs no loop optimisation, and at -O1 GCC compiles a big
# model's jets several times faster for ~2 % more instructions (HORUS,
# docs/benchmarks.md). Default: the library's -O3.
# WRT "x,y,mu": the kernel of the model augmented with these first-order
# sensitivities (taylorc emit-cpp --wrt; docs/sensitivities.md).
# BATCH 4 (or 2 4 8): also the model's batch kernels of these lane widths
# (1, 2, 4, 8; taylorc emit-cpp --batch, docs/batch.md) in <stem>_batch.cpp:
# `#include "<target>/<stem>_batch.hpp"` and call
# taylorc::generated::<model name>::make_batch_kernel(W). One loop-form
# instantiation per width on GCC/Clang vector types (W = 8 is two AVX2 or
# one AVX-512 register with NATIVE, else SSE2 pairs).
# The same file serves this tree and installed packages (taylorcConfig.cmake
# includes it): taylorc::taylorc and taylorc::runtime are aliases here and
# imported targets there.
option(TAYLORC_NATIVE_KERNELS "Build the generated model kernels with -march=native" OFF)

function(taylorc_add_model target model)
  cmake_parse_arguments(ARG "NATIVE" "WRT;JETS_OPT" "DEPENDS;UNROLL_ORDERS;FIXED_ORDERS;BATCH" ${ARGN})
  set(unroll "")
  if(ARG_UNROLL_ORDERS)
    list(JOIN ARG_UNROLL_ORDERS "," unroll_list)
    set(unroll --unroll-orders "${unroll_list}")
  endif()
  if(ARG_FIXED_ORDERS)
    list(JOIN ARG_FIXED_ORDERS "," fixed_list)
    list(APPEND unroll --fixed-orders "${fixed_list}")
  endif()
  if(ARG_BATCH)
    list(JOIN ARG_BATCH "," batch_list)
    list(APPEND unroll --batch "${batch_list}")
  endif()
  set(wrt "")
  if(ARG_WRT)
    set(wrt --wrt "${ARG_WRT}")
  endif()
  get_filename_component(model_abs "${model}" ABSOLUTE)
  get_filename_component(stem "${model}" NAME_WE)
  set(out_dir "${CMAKE_BINARY_DIR}/generated/${target}")
  set(deps "${model_abs}")
  foreach(dep IN LISTS ARG_DEPENDS)
    get_filename_component(dep_abs "${dep}" ABSOLUTE)
    list(APPEND deps "${dep_abs}")
  endforeach()
  set(outputs "${out_dir}/${stem}.hpp" "${out_dir}/${stem}.cpp")
  if(ARG_UNROLL_ORDERS)
    list(APPEND outputs "${out_dir}/${stem}_jets.cpp")  # the straight-line jets
  endif()
  if(ARG_BATCH)
    list(APPEND outputs "${out_dir}/${stem}_batch.hpp" "${out_dir}/${stem}_batch.cpp")
  endif()
  add_custom_command(
    OUTPUT ${outputs}
    COMMAND taylorc::taylorc emit-cpp "${model_abs}" -o "${out_dir}" --stem "${stem}" ${unroll} ${wrt}
    DEPENDS taylorc::taylorc ${deps}
    COMMENT "taylorc: generating C++ kernel of ${model}"
    VERBATIM)
  add_library(${target} STATIC ${outputs})
  target_include_directories(${target} PUBLIC "${CMAKE_BINARY_DIR}/generated")
  target_link_libraries(${target} PUBLIC taylorc::runtime)
  if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(${target} PRIVATE $<$<NOT:$<CONFIG:Debug>>:-O3> -fno-math-errno -ffp-contract=off)
    if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
      # The straight-line jets are latency-bound chains: GCC's SLP packing of
      # neighbouring rows (vinsertf128/vunpcklpd shuffles) made them ~15 %
      # slower (Kepler orders 11/19, docs/benchmarks.md).
      target_compile_options(${target} PRIVATE -fno-tree-slp-vectorize)
    endif()
    if(ARG_UNROLL_ORDERS AND ARG_JETS_OPT)
      set_source_files_properties("${out_dir}/${stem}_jets.cpp" PROPERTIES COMPILE_OPTIONS "-${ARG_JETS_OPT}")
    endif()
    if(ARG_NATIVE OR TAYLORC_NATIVE_KERNELS)
      target_compile_options(${target} PRIVATE -march=native)
      if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
        # GCC 12 with -march=native (AVX2 here) warns "iteration 2147483647 invokes undefined
        # behavior" on the loop form's rec::weighted_convolution (HORUS's
        # sin_cos rows), whose trip count is the order: a false positive.
        target_compile_options(${target} PRIVATE -Wno-aggressive-loop-optimizations)
      endif()
    endif()
  endif()
endfunction()

# Generated C++ kernels of the shipped models: target model_<stem> for each,
# and `models` linking them all.
# Built for the host CPU (-march=native, as the JIT and heyoka compile theirs:
# AVX's three-operand forms, -16 % instructions in HORUS's order-7 jet; still
# bit-identical, -ffp-contract=off): the reentry app and the tests run where
# they were built. TAYLORC_PORTABLE_KERNELS=ON for binaries (an installed
# `reentry`, a package) that must run on any machine of the architecture.
# (A consumer's taylorc_add_model keeps its default: portable unless NATIVE.)
option(TAYLORC_PORTABLE_KERNELS "Build the shipped models' kernels for any CPU of the architecture, not -march=native" OFF)
set(TAYLORC_SHIPPED_NATIVE "")
if(NOT TAYLORC_PORTABLE_KERNELS)
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag(-march=native TAYLORC_HAS_MARCH_NATIVE)
  if(TAYLORC_HAS_MARCH_NATIVE)
    set(TAYLORC_SHIPPED_NATIVE NATIVE)
  endif()
endif()
set(TAYLORC_SHIPPED_MODELS example13 kepler pendulum lotka_volterra functions ball)
add_library(models INTERFACE)
foreach(m IN LISTS TAYLORC_SHIPPED_MODELS)
  # The small models also get straight-line double kernels at two orders,
  # which the tests compare with the interpreter like the loop form (every
  # operation, piecewise branches, tables and modes among them).
  # (Order 30 straight-line only for the two smallest: GCC's time grows with
  # rows x order^2.)
  set(unroll 5 12)
  if(m STREQUAL "kepler" OR m STREQUAL "example13")
    set(unroll 5 30)
  endif()
  # Batch kernels (docs/batch.md) of three small models for the tests
  # (tests/batch/test_batch_cpp.cpp: the generated C++ against the batch
  # interpreter); one loop-form instantiation per width, a few seconds each.
  set(batch "")
  if(m STREQUAL "kepler")
    set(batch BATCH 2 4 8)
  elseif(m STREQUAL "ball")
    set(batch BATCH 4 8)
  elseif(m STREQUAL "functions")
    set(batch BATCH 4)
  endif()
  taylorc_add_model(model_${m} ${m}.ode UNROLL_ORDERS ${unroll} ${batch} ${TAYLORC_SHIPPED_NATIVE})
  target_link_libraries(models INTERFACE model_${m})
endforeach()

# The HORUS reentry models (the reentry application's `--backend cpp`).
file(GLOB TAYLORC_HORUS_PARTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/horus/*.ode)
# The double kernels at the reentry app's automatic orders for the paper's
# tolerances 1e-5, 1e-6, 1e-7, 1e-8, 1e-10 (simulate's default), 1e-12 and
# 1e-14 (7, 8, 10, 11, 13, 15, 18: runtime/integrator/step_control.hpp)
# straight-line, split by order, in <stem>_jets.cpp at -O1 (a fraction of
# -O3's compile time for ~2 % more instructions); the loop form at other
# orders. With fused sums the expanded orders 15 and 18 are 346 and 478 KB
# of code per jet and run faster than their sums as loops (emit_cpp's
# kLoopSumsCells; docs/benchmarks.md, "kcpp" and "khigh").
set(TAYLORC_HORUS_ORDERS UNROLL_ORDERS 7 8 10 11 13 15 18 JETS_OPT O1)
taylorc_add_model(model_horus horus.ode DEPENDS ${TAYLORC_HORUS_PARTS} ${TAYLORC_HORUS_ORDERS} ${TAYLORC_SHIPPED_NATIVE})
taylorc_add_model(model_horus_wind horus_wind.ode DEPENDS ${TAYLORC_HORUS_PARTS} ${TAYLORC_HORUS_ORDERS} ${TAYLORC_SHIPPED_NATIVE})
# The same no-wind physics in Earth-fixed Cartesian states (the paper's RKF
# states without wind).
taylorc_add_model(model_horus_cartesian horus_cartesian.ode DEPENDS ${TAYLORC_HORUS_PARTS} ${TAYLORC_SHIPPED_NATIVE})

# Benchmarks: Google Benchmark, -O3 -march=native (the generated kernels they
# use are built NATIVE: -O3 -march=native, see generated/TaylorcAddModel.cmake).
set(TAYLORC_BENCH_FLAGS -O3 -march=native)

# taylorc_add_bench(<name> <libraries>... [MODELS]): <name>.cpp linked with the
# libraries and Google Benchmark; MODELS: it reads models/ (TAYLORC_MODELS_DIR).
function(taylorc_add_bench name)
  cmake_parse_arguments(ARG "MODELS" "" "" ${ARGN})
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${ARG_UNPARSED_ARGUMENTS} benchmark::benchmark)
  target_compile_options(${name} PRIVATE ${TAYLORC_BENCH_FLAGS})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  if(ARG_MODELS)
    target_compile_definitions(${name} PRIVATE TAYLORC_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
  endif()
  taylorc_warnings(${name})
endfunction()

foreach(m kepler example13)
  # Kepler's generated batch kernels (BATCH) for bench_batch's C++ rows.
  set(batch "")
  if(m STREQUAL "kepler")
    set(batch BATCH 2 4 8)
  endif()
  taylorc_add_model(bench_model_${m} ${PROJECT_SOURCE_DIR}/models/${m}.ode UNROLL_ORDERS 10 11 19 20 30 ${batch} NATIVE)
endforeach()

taylorc_add_bench(bench_kernels compiler bench_model_kepler bench_model_example13 MODELS)
taylorc_add_bench(bench_root_finding runtime)
taylorc_add_bench(bench_events runtime)
taylorc_add_bench(bench_jit compiler_llvm MODELS)

# RKF5(6) vs boost::odeint (dopri5, rkf78) vs Taylor on Kepler. Its own copy
# of the Kepler kernel, unrolled at the Taylor integrator's automatic orders
# for the benchmark's tolerances (1e-6, 1e-9, 1e-12 -> 8, 12, 15).
taylorc_add_model(bench_rk_model_kepler ${PROJECT_SOURCE_DIR}/models/kepler.ode UNROLL_ORDERS 8 12 15 NATIVE)
taylorc_add_bench(bench_rk runtime bench_rk_model_kepler Boost::boost)

# N-body at order 19 (issue 10): JIT compile time and µs per step for N = 3,
# 10, 30; --write-init=DIR writes the models and states for heyoka's anchor.
taylorc_add_bench(bench_nbody compiler_llvm)

# Sensitivities: a HORUS flight with 12 of them against the plain flight.
taylorc_add_bench(bench_sensitivity compiler_llvm MODELS)

# Batch mode (issue 12): Kepler jets per trajectory-step, scalar vs batch.
taylorc_add_bench(bench_batch compiler_llvm bench_model_kepler MODELS)

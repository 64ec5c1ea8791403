# Benchmarks: Google Benchmark, -O3 -march=native (the generated kernels they
# use are built NATIVE: -O3 -march=native, see generated/TaylorcAddModel.cmake).
set(TAYLORC_BENCH_FLAGS -O3 -march=native)

foreach(m kepler example13)
  taylorc_add_model(bench_model_${m} ${PROJECT_SOURCE_DIR}/models/${m}.ode UNROLL_ORDERS 10 11 19 20 30 NATIVE)
endforeach()

add_executable(bench_kernels bench_kernels.cpp)
target_link_libraries(bench_kernels PRIVATE compiler bench_model_kepler bench_model_example13 benchmark::benchmark)
target_compile_options(bench_kernels PRIVATE ${TAYLORC_BENCH_FLAGS})
target_compile_definitions(bench_kernels PRIVATE TAYLORC_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
taylorc_warnings(bench_kernels)

add_executable(bench_root_finding bench_root_finding.cpp)
target_link_libraries(bench_root_finding PRIVATE runtime benchmark::benchmark)
target_compile_options(bench_root_finding PRIVATE ${TAYLORC_BENCH_FLAGS})
taylorc_warnings(bench_root_finding)

add_executable(bench_events bench_events.cpp)
target_link_libraries(bench_events PRIVATE runtime benchmark::benchmark)
target_compile_options(bench_events PRIVATE ${TAYLORC_BENCH_FLAGS})
taylorc_warnings(bench_events)

add_executable(bench_jit bench_jit.cpp)
target_link_libraries(bench_jit PRIVATE compiler_llvm benchmark::benchmark)
target_compile_options(bench_jit PRIVATE ${TAYLORC_BENCH_FLAGS})
target_compile_definitions(bench_jit PRIVATE TAYLORC_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
taylorc_warnings(bench_jit)

# RKF5(6) vs boost::odeint (dopri5, rkf78) vs Taylor on Kepler. Its own copy
# of the Kepler kernel, unrolled at the Taylor integrator's automatic orders
# for the benchmark's tolerances (1e-6, 1e-9, 1e-12 -> 8, 12, 15).
taylorc_add_model(bench_rk_model_kepler ${PROJECT_SOURCE_DIR}/models/kepler.ode UNROLL_ORDERS 8 12 15 NATIVE)
add_executable(bench_rk bench_rk.cpp)
target_link_libraries(bench_rk PRIVATE runtime bench_rk_model_kepler Boost::boost benchmark::benchmark)
target_compile_options(bench_rk PRIVATE ${TAYLORC_BENCH_FLAGS})
taylorc_warnings(bench_rk)

# N-body at order 19 (issue 10): JIT compile time and µs per step for N = 3,
# 10, 30; --write-init=DIR writes the models and states for heyoka's anchor.
add_executable(bench_nbody bench_nbody.cpp)
target_link_libraries(bench_nbody PRIVATE compiler_llvm benchmark::benchmark)
target_compile_options(bench_nbody PRIVATE ${TAYLORC_BENCH_FLAGS})
target_include_directories(bench_nbody PRIVATE ${PROJECT_SOURCE_DIR})
taylorc_warnings(bench_nbody)

# Sensitivities: a HORUS flight with 12 of them against the plain flight.
add_executable(bench_sensitivity bench_sensitivity.cpp)
target_link_libraries(bench_sensitivity PRIVATE compiler_llvm benchmark::benchmark)
target_compile_options(bench_sensitivity PRIVATE ${TAYLORC_BENCH_FLAGS})
target_compile_definitions(bench_sensitivity PRIVATE TAYLORC_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
taylorc_warnings(bench_sensitivity)

# Batch mode (issue 12): Kepler jets per trajectory-step, scalar vs batch.
add_executable(bench_batch bench_batch.cpp)
target_link_libraries(bench_batch PRIVATE compiler_llvm benchmark::benchmark)
target_compile_options(bench_batch PRIVATE ${TAYLORC_BENCH_FLAGS})
target_compile_definitions(bench_batch PRIVATE TAYLORC_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
taylorc_warnings(bench_batch)

# runtime: kernel ABI, recurrences, integrators. Depends on nothing of ours.
add_library(runtime
  kernel/kernel.cpp
  integrator/taylor_integrator.cpp
  batch/batch_integrator.cpp
  events/root_finders.cpp
  events/event_engine.cpp
  discontinuity/layer.cpp
  discontinuity/saltation.cpp
  tables/table.cpp
  tables/table_builders.cpp
  tables/table_csv.cpp
  rk/kernel_rhs.cpp
  rk/rkf_integrator.cpp
  rk/rkf_gstop.cpp
)
# Headers are included as "runtime/...", "compiler/..." from the source root
# in the tree and from include/taylorc in an install (cmake/Package.cmake),
# where include/ has the umbrella header <taylorc/taylorc.hpp> (in the tree:
# include/taylorc/taylorc.hpp).
target_include_directories(runtime PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                                          $<INSTALL_INTERFACE:include/taylorc> $<INSTALL_INTERFACE:include>)
target_compile_features(runtime PUBLIC cxx_std_20)
add_library(taylorc::runtime ALIAS runtime)
target_link_libraries(runtime PUBLIC Eigen3::Eigen quadmath)
# Eigen types cross this library's API and its users may be built with other
# SIMD flags (bench: -march=native). Eigen's heap allocator depends on them:
# plain malloc for SSE, its own aligned malloc for AVX/AVX-512, so a vector
# allocated here and freed in an AVX translation unit corrupts the heap.
# Everyone linking runtime uses Eigen's aligned allocator (whose free works
# whatever alignment allocated) and the same static alignment (16 bytes).
target_compile_definitions(runtime PUBLIC EIGEN_MALLOC_ALREADY_ALIGNED=0 EIGEN_MAX_ALIGN_BYTES=16)
taylorc_warnings(runtime)

# runtime: kernel ABI, recurrences, integrators. Depends on nothing of ours.
add_library(runtime
  kernel/kernel.cpp
  integrator/taylor_integrator.cpp
)
target_include_directories(runtime PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(runtime PUBLIC Eigen3::Eigen quadmath)
taylorc_warnings(runtime)

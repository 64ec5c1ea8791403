# The reentry application (docs/reentry.md): reentry_lib (everything, for
# the tests in tests/reentry) and the `reentry` executable.
find_package(NLopt CONFIG QUIET PATHS /usr/lib/x86_64-linux-gnu/cmake/nlopt_cxx)

add_library(reentry_lib STATIC
  csv.cpp
  wind.cpp
  kernels.cpp
  output_evaluator.cpp
  flight.cpp
  flight_taylor.cpp
  flight_rk.cpp
  reference.cpp
  compare.cpp
  cmd_compare.cpp
  report.cpp
  cmd_simulate.cpp
  simulate_run.cpp
  cmd_wind.cpp
  cmd_bench.cpp
  cmd_optimize.cpp
  optimize.cpp
)
target_include_directories(reentry_lib PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(reentry_lib PUBLIC compiler compiler_llvm runtime model_horus model_horus_wind model_horus_cartesian
                      CLI11::CLI11 nlohmann_json::nlohmann_json Boost::boost)
target_compile_definitions(reentry_lib PRIVATE TAYLORC_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
# The wind generator rounds every operation as IEEE-754 says (portable seeds).
set_source_files_properties(wind.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")
if(TARGET NLopt::nlopt_cxx)
  target_link_libraries(reentry_lib PUBLIC NLopt::nlopt_cxx)
  target_compile_definitions(reentry_lib PUBLIC TAYLORC_HAS_NLOPT=1)
elseif(TARGET NLopt::nlopt)
  target_link_libraries(reentry_lib PUBLIC NLopt::nlopt)
  target_compile_definitions(reentry_lib PUBLIC TAYLORC_HAS_NLOPT=1)
else()
  message(STATUS "reentry: NLopt not found (libnlopt-cxx-dev): `reentry optimize` disabled")
endif()
taylorc_warnings(reentry_lib)

add_executable(reentry main.cpp)
target_link_libraries(reentry PRIVATE reentry_lib)
taylorc_warnings(reentry)

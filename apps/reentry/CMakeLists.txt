# The reentry application (docs/reentry.md): reentry_lib (everything, for
# the tests in tests/reentry) and the `reentry` executable.
find_package(NLopt CONFIG QUIET PATHS /usr/lib/x86_64-linux-gnu/cmake/nlopt_cxx)
# Monte Carlo campaigns on every core (libtbb-dev).
find_package(TBB REQUIRED)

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
  flight_gradient.cpp
  option_checks.cpp
  campaign.cpp
  campaign_batch.cpp
  campaign_batch_width.cpp
  campaign_csv.cpp
  campaign_runner.cpp
  campaign_writer.cpp
  campaign_summary.cpp
  progress.cpp
  interrupt.cpp
  cmd_montecarlo.cpp
  tables.cpp
  tables_checkpoint.cpp
  tables_lanes.cpp
  tables_markdown.cpp
  cmd_tables.cpp
  workprecision.cpp
  cmd_workprecision.cpp
  campaign_manifest.cpp
)
# The campaign's manifest names the code that wrote the rows.
execute_process(COMMAND git -C ${PROJECT_SOURCE_DIR} describe --always --dirty OUTPUT_VARIABLE TAYLORC_GIT_DESCRIBE
                OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
set_source_files_properties(campaign_manifest.cpp PROPERTIES COMPILE_DEFINITIONS
                            TAYLORC_CODE_VERSION="taylorc ${PROJECT_VERSION} ${TAYLORC_GIT_DESCRIBE}")

# Campaigns over MPI ranks (docs/scaling.md): Open MPI (libopenmpi-dev). Only
# campaign_mpi.cpp sees mpi.h (its include directories on that file alone).
set(MPI_CXX_SKIP_MPICXX ON)
find_package(MPI COMPONENTS CXX QUIET)
include(CMakeDependentOption)
cmake_dependent_option(TAYLORC_WITH_MPI "reentry montecarlo under mpirun (Open MPI)" ON "MPI_CXX_FOUND" OFF)
if(TAYLORC_WITH_MPI)
  target_sources(reentry_lib PRIVATE campaign_mpi.cpp)
  set_source_files_properties(campaign_mpi.cpp PROPERTIES INCLUDE_DIRECTORIES "${MPI_CXX_INCLUDE_DIRS}"
                              COMPILE_DEFINITIONS "OMPI_SKIP_MPICXX=1;MPICH_SKIP_MPICXX=1")
  target_link_libraries(reentry_lib PUBLIC ${MPI_CXX_LIBRARIES})
  message(STATUS "reentry: MPI campaigns on (${MPIEXEC_EXECUTABLE})")
else()
  target_sources(reentry_lib PRIVATE campaign_no_mpi.cpp)
  message(STATUS "reentry: MPI campaigns off (TAYLORC_WITH_MPI, libopenmpi-dev)")
endif()
target_include_directories(reentry_lib PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(reentry_lib PUBLIC compiler compiler_llvm runtime model_horus model_horus_wind model_horus_cartesian
                      CLI11::CLI11 nlohmann_json::nlohmann_json Boost::boost TBB::tbb)
target_compile_definitions(reentry_lib PRIVATE TAYLORC_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
# `reentry workprecision --png` runs scripts/plot_workprecision.py.
set_source_files_properties(cmd_workprecision.cpp PROPERTIES COMPILE_DEFINITIONS
                            TAYLORC_SCRIPTS_DIR="${PROJECT_SOURCE_DIR}/scripts")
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

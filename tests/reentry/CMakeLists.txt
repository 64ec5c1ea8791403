# The reentry application (apps/reentry): wind profiles, flights, reports,
# the command line.
add_executable(reentry_tests
  test_wind.cpp
  test_flight.cpp
  test_cli.cpp
  test_compare.cpp
  test_campaign.cpp
  test_montecarlo.cpp
  test_resume.cpp
  test_gradient.cpp
)
target_link_libraries(reentry_tests PRIVATE reentry_lib GTest::gtest_main)
target_compile_definitions(reentry_tests PRIVATE
  TAYLORC_MODELS_DIR="${PROJECT_SOURCE_DIR}/models"
  REENTRY_EXE="$<TARGET_FILE:reentry>")
add_dependencies(reentry_tests reentry)
taylorc_warnings(reentry_tests)
taylorc_test_pch(reentry_tests <gtest/gtest.h> <cmath> <cstdio> <fstream>)
gtest_discover_tests(reentry_tests TEST_PREFIX "reentry." DISCOVERY_TIMEOUT 60)
if(TAYLORC_WITH_MPI)
  # test_resume.cpp runs campaigns under mpirun -np 2 --oversubscribe.
  set_source_files_properties(test_resume.cpp PROPERTIES COMPILE_DEFINITIONS TAYLORC_MPIEXEC="${MPIEXEC_EXECUTABLE}")
endif()

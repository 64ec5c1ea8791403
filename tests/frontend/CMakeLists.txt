# Front-end tests: diagnostics, parser, checker, and golden error messages.
add_executable(frontend_tests
  expr_text.cpp
  diagnostic_test.cpp
  parse_test.cpp
  check_test.cpp
  events_test.cpp
  import_test.cpp
  robustness_test.cpp
  errors_test.cpp
)
target_link_libraries(frontend_tests PRIVATE compiler GTest::gtest_main)
target_compile_definitions(frontend_tests PRIVATE
  TAYLORC_FRONTEND_ERRORS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/errors"
  TAYLORC_FRONTEND_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
taylorc_warnings(frontend_tests)
taylorc_test_pch(frontend_tests <gtest/gtest.h> ${PROJECT_SOURCE_DIR}/compiler/check/load.hpp expr_text.hpp)
gtest_discover_tests(frontend_tests)

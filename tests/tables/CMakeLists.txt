# Runtime tables (runtime/tables).
add_executable(test_tables
  test_table.cpp
  test_table_builders.cpp
  test_table_csv.cpp
)
target_link_libraries(test_tables PRIVATE runtime GTest::gtest_main)
taylorc_warnings(test_tables)
taylorc_test_pch(test_tables <gtest/gtest.h> <cmath> ${PROJECT_SOURCE_DIR}/runtime/tables/table_builders.hpp)
gtest_discover_tests(test_tables)

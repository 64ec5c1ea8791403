#include "runtime/tables/table_csv.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "runtime/tables/table_builders.hpp"

namespace taylorc::tables {
namespace {

namespace fs = std::filesystem;

// A file in a fresh temporary directory, removed with the fixture.
class TableCsv : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("taylorc_table_csv_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string write(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    std::ofstream(p) << text;
    return p.string();
  }

  // The message of the runtime_error that reading `text` as `kind` throws.
  std::string points_error(const std::string& text) {
    const std::string path = write("points.csv", text);
    try {
      read_points_csv(path);
    } catch (const std::runtime_error& e) {
      return std::string(e.what()).substr(path.size());
    }
    return "no error";
  }
  std::string coeffs_error(const std::string& text) {
    const std::string path = write("coeffs.csv", text);
    try {
      read_coeffs_csv(path);
    } catch (const std::runtime_error& e) {
      return std::string(e.what()).substr(path.size());
    }
    return "no error";
  }

  fs::path dir_;
};

TEST_F(TableCsv, ReadsPoints) {
  const std::string path = write("points.csv",
                                 "# wind profile\n"
                                 "x,y\n"
                                 "0, 1.5\n"
                                 "\n"
                                 "  1e3 ,-2\r\n"
                                 "# a comment between rows\n"
                                 "2500,+3.25e-1\n");
  const TablePoints p = read_points_csv(path);
  ASSERT_EQ(p.x.size(), 3);
  EXPECT_EQ(p.x[1], 1000.0);
  EXPECT_EQ(p.y[0], 1.5);
  EXPECT_EQ(p.y[1], -2.0);
  EXPECT_EQ(p.y[2], 0.325);
  const Table t = pchip_table(p.x, p.y);
  EXPECT_EQ(t.evaluate(1000.0), -2.0);
}

TEST_F(TableCsv, BadPointFilesNameTheLine) {
  EXPECT_EQ(points_error(""), ":0: empty file, expected the header 'x,y'");
  EXPECT_EQ(points_error("x,z\n0,1\n"), ":1: expected the header 'x,y', got 'x,z'");
  EXPECT_EQ(points_error("x,y\n0,1\n1,2,3\n"), ":3: expected 2 fields 'x,y', got 3");
  EXPECT_EQ(points_error("x,y\n0,1\n1,abc\n"), ":3: bad number 'abc' for y");
  EXPECT_EQ(points_error("x,y\n0,1\n1,2x\n"), ":3: bad number '2x' for y");
  EXPECT_EQ(points_error("x,y\n0,1\n,2\n"), ":3: missing value for x");
  EXPECT_EQ(points_error("x,y\n0,1\n1,nan\n"), ":3: y is not finite");
  EXPECT_EQ(points_error("x,y\n0,1\n\n0,2\n"), ":4: x must increase strictly (0 after 0)");
  EXPECT_EQ(points_error("x,y\n0,1\n"), ":2: needs at least 2 points, got 1");
  EXPECT_THROW(read_points_csv((dir_ / "missing.csv").string()), std::runtime_error);
}

TEST_F(TableCsv, ReadsCoefficientsWithEitherFinalLine) {
  for (const char* last : {"4\n", "4,,,,\n", "4", " 4 , , , , \r\n"}) {
    const std::string path = write("coeffs.csv", std::string("x,c0,c1,c2,c3\n"
                                                             "0,1,0.5,0,0\n"
                                                             "2,2,0.5,0.25,-0.125\n") +
                                                     last);
    const Table t = read_coeffs_csv(path);
    ASSERT_EQ(t.segments(), 2);
    EXPECT_EQ(t.back(), 4.0);
    EXPECT_EQ(t.segment_coefficients(1), (SegmentRecord{2, 2, 0.5, 0.25, -0.125}));
    EXPECT_DOUBLE_EQ(t.evaluate(3), 2 + 0.5 + 0.25 - 0.125);
  }
}

TEST_F(TableCsv, BadCoefficientFilesNameTheLine) {
  const std::string header = "x,c0,c1,c2,c3\n";
  EXPECT_EQ(coeffs_error("x,y\n"), ":1: expected the header 'x,c0,c1,c2,c3', got 'x,y'");
  EXPECT_EQ(coeffs_error(header + "0,1,2,3,4\n"), ":2: missing the final knot line (x_n with no coefficients)");
  EXPECT_EQ(coeffs_error(header + "0,1,2,3\n1\n"),
            ":2: expected 5 fields 'x,c0,c1,c2,c3' (or the final knot alone), got 4");
  EXPECT_EQ(coeffs_error(header + "0,1,,3,4\n1\n"), ":2: missing value for c1");
  EXPECT_EQ(coeffs_error(header + "0,1,2,3,4\n1\n2,1,1,1,1\n"), ":4: data after the final knot line");
  EXPECT_EQ(coeffs_error(header + "0,1,2,3,4\n-1\n"), ":3: x must increase strictly (-1 after 0)");
  EXPECT_EQ(coeffs_error(header + "0\n"), ":2: needs at least one segment before the final knot");
  EXPECT_EQ(coeffs_error(header + "0,1,2,inf,4\n1\n"), ":2: c2 is not finite");
}

TEST_F(TableCsv, CoefficientFilesRoundTripExactly) {
  Eigen::VectorXd x(5), y(5);
  x << 0, 0.1, 0.35, 1.0 / 3.0 + 1, 2;
  y << 1, -0.7, 2.0 / 3.0, M_PI, 0;
  const Table spline = natural_spline_table(x, y);
  const std::string path = (dir_ / "spline.csv").string();
  write_coeffs_csv(spline, path);
  const Table back = read_coeffs_csv(path);
  EXPECT_EQ(back.knots(), spline.knots());
  EXPECT_EQ(back.coefficients(), spline.coefficients());
}

TEST(TableCsvStream, ParsesFromAStream) {
  std::istringstream in("x,y\n1,2\n3,4\n");
  const TablePoints p = parse_points_csv(in, "inline");
  EXPECT_EQ(p.x.size(), 2);
  std::istringstream bad("x,y\n1\n");
  try {
    parse_points_csv(bad, "inline");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "inline:2: expected 2 fields 'x,y', got 1");
  }
}

}  // namespace
}  // namespace taylorc::tables

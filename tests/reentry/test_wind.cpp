// Wind profiles: portable random numbers, the generator's statistics, the
// moving average, the splines, the profile file format.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <string>

#include "apps/reentry/csv.hpp"
#include "apps/reentry/wind.hpp"

namespace taylorc::reentry {
namespace {

const std::string kStats = std::string(TAYLORC_MODELS_DIR) + "/data/wind_statistics_summary.csv";

std::string temp_path(const std::string& name) { return (std::string(::testing::TempDir()) + "/reentry_test_" + name); }

void write_file(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

TEST(PortableMath, LogMatchesLibmToAnUlp) {
  PortableNormal rng(5);
  for (int i = 0; i < 20000; ++i) {
    const double x = std::ldexp(rng.uniform(), static_cast<int>(rng.uniform() * 200) - 100);
    const double a = portable_log(x), b = std::log(x);
    EXPECT_LE(std::fabs(a - b), 2 * std::numeric_limits<double>::epsilon() * std::fabs(b) + 1e-300) << x;
  }
  EXPECT_EQ(portable_log(1.0), 0.0);
  EXPECT_THROW(portable_log(0.0), std::domain_error);
  EXPECT_THROW(portable_log(-1.0), std::domain_error);
}

TEST(PortableMath, ExpMatchesLibm) {
  for (double x = -20; x <= 20; x += 0.0137) EXPECT_NEAR(portable_exp(x), std::exp(x), 1e-14 * std::exp(x)) << x;
}

TEST(PortableMath, NormalsHaveUnitVariance) {
  PortableNormal rng(11);
  const int n = 200000;
  double s = 0, s2 = 0, s4 = 0;
  for (int i = 0; i < n; ++i) {
    const double z = rng.normal();
    s += z;
    s2 += z * z;
    s4 += z * z * z * z;
  }
  EXPECT_NEAR(s / n, 0.0, 0.01);
  EXPECT_NEAR(s2 / n, 1.0, 0.01);
  EXPECT_NEAR(s4 / n, 3.0, 0.06);  // Gaussian kurtosis
}

// The numbers a seed gives are fixed by the standard's mt19937_64 and this
// project's arithmetic: the same on every platform (a change here changes
// every published wind profile).
TEST(WindGenerator, SeedGivesFixedNumbers) {
  PortableNormal rng(1);
  EXPECT_EQ(rng.uniform(), (static_cast<double>(std::mt19937_64(1)() >> 11) + 0.5) * 0x1.0p-53);
  const GeneratedWind g = generate_wind(read_wind_statistics(kStats), 1);
  EXPECT_EQ(g.east_sign, -1.0);
  EXPECT_EQ(g.raw.v[0][0], -3.4194314227370284);
  EXPECT_EQ(g.raw.v[1][0], -0.45427343801060216);
  EXPECT_EQ(g.raw.v[2][0], -0.018921206329893081);
  EXPECT_EQ(g.raw.v[0][1], -4.1883023888085242);
  EXPECT_EQ(g.smoothed.v[0][1], -2.5342484261052198);
  EXPECT_EQ(g.smoothed.v[2][1], 0.32009170257728431);
}

TEST(WindGenerator, SameSeedSameProfileOtherSeedOther) {
  const WindStatistics st = read_wind_statistics(kStats);
  const GeneratedWind a = generate_wind(st, 42), b = generate_wind(st, 42), c = generate_wind(st, 43);
  ASSERT_EQ(a.smoothed.size(), 76u);
  EXPECT_EQ(a.smoothed.alt_m.front(), 0.0);
  EXPECT_EQ(a.smoothed.alt_m.back(), 150000.0);
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(a.smoothed.v[k], b.smoothed.v[k]);
    EXPECT_NE(a.smoothed.v[k], c.smoothed.v[k]);
  }
}

TEST(WindGenerator, SamplesFollowTheStatistics) {
  const WindStatistics st = read_wind_statistics(kStats);
  const int n = 2000;
  const std::size_t k40 = 20, k41 = 21;  // 40 and 42 km
  double mean_e = 0, var_n = 0, var_e = 0, var_d = 0, cov = 0;
  int plus = 0;
  for (int s = 0; s < n; ++s) {
    const GeneratedWind g = generate_wind(st, static_cast<std::uint64_t>(s));
    plus += g.east_sign > 0;
    const double pn = g.raw.v[0][k40], pe = g.raw.v[1][k40] - g.mean.v[1][k40], pd = g.raw.v[2][k40];
    mean_e += g.raw.v[1][k40] * g.east_sign;
    var_n += pn * pn;
    var_e += pe * pe;
    var_d += pd * pd;
    cov += pn / st.interp(st.sd_north, 40000) * g.raw.v[0][k41] / st.interp(st.sd_north, 42000);
    EXPECT_EQ(g.mean.v[0][k40], 0.0);
    EXPECT_EQ(g.mean.v[1][k40], g.east_sign * 23.2);  // hwm_absu_mean at 40 km
  }
  EXPECT_NEAR(plus / double(n), 0.5, 0.05);
  EXPECT_NEAR(mean_e / n, 23.2, 0.1 * 13.6);
  EXPECT_NEAR(std::sqrt(var_n / n), 6.3, 0.1 * 6.3);    // gram_v_sd at 40 km
  EXPECT_NEAR(std::sqrt(var_e / n), 13.6, 0.1 * 13.6);  // gram_u_sd
  EXPECT_NEAR(std::sqrt(var_d / n), 0.75, 0.1 * 0.75);  // gram_w_sd
  EXPECT_NEAR(cov / n, std::exp(-2.0 / 8.0), 0.06);     // AR(1), L = 8 km
}

TEST(WindGenerator, StatisticsAbove130kmHeld) {
  const WindStatistics st = read_wind_statistics(kStats);
  EXPECT_EQ(st.alt_m.back(), 130000.0);
  EXPECT_EQ(st.interp(st.sd_east, 150000), st.sd_east.back());
  EXPECT_DOUBLE_EQ(st.interp(st.sd_east, 41000), 0.5 * (13.6 + 14.1));
}

TEST(WindGenerator, MovingAverageCutAtTheEnds) {
  const std::vector<double> y = {1, 2, 4, 8, 16, 32, 64};
  const std::vector<double> m = moving_average(y, 5);
  EXPECT_DOUBLE_EQ(m[0], (1 + 2 + 4) / 3.0);
  EXPECT_DOUBLE_EQ(m[1], (1 + 2 + 4 + 8) / 4.0);
  EXPECT_DOUBLE_EQ(m[3], (2 + 4 + 8 + 16 + 32) / 5.0);
  EXPECT_DOUBLE_EQ(m[6], (16 + 32 + 64) / 3.0);
  EXPECT_THROW(moving_average(y, 4), std::invalid_argument);
}

TEST(WindGenerator, SmoothedIsTheMovingAverageOfRaw) {
  const GeneratedWind g = generate_wind(read_wind_statistics(kStats), 3);
  for (int c = 0; c < 3; ++c) EXPECT_EQ(g.smoothed.v[c], moving_average(g.raw.v[c], 5));
}

TEST(WindGenerator, NaturalSplinesThroughTheSmoothedSamples) {
  const GeneratedWind g = generate_wind(read_wind_statistics(kStats), 9);
  const auto t = wind_tables(g.smoothed);
  for (int c = 0; c < 3; ++c) {
    ASSERT_EQ(t[c].segments(), 75);
    for (std::size_t i = 0; i < g.smoothed.size(); ++i)
      EXPECT_NEAR(t[c].evaluate(g.smoothed.alt_m[i]), g.smoothed.v[c][i], 1e-12 * (1 + std::fabs(g.smoothed.v[c][i])));
    EXPECT_NEAR(t[c].coefficients()(0, 2), 0.0, 1e-18);  // f'' = 0 at 0 km
    const double h = 2000.0;                             // f'' at 150 km from the last segment
    const auto last = t[c].coefficients().row(74);
    EXPECT_NEAR(2 * last[2] + 6 * last[3] * h, 0.0, 1e-15);
    EXPECT_EQ(t[c].evaluate(200000.0), t[c].evaluate(150000.0));  // end values held
    EXPECT_EQ(t[c].evaluate(-100.0), g.smoothed.v[c][0]);
  }
}

TEST(WindFile, ExportThenLoadGivesTheSameDoubles) {
  const GeneratedWind g = generate_wind(read_wind_statistics(kStats), 77);
  const std::string path = temp_path("wind_roundtrip.csv");
  write_wind_csv(g.smoothed, path);
  const WindSamples w = read_wind_csv(path);
  EXPECT_EQ(w.alt_m, g.smoothed.alt_m);
  for (int c = 0; c < 3; ++c) EXPECT_EQ(w.v[c], g.smoothed.v[c]);
}

TEST(WindFile, MalformedFilesAreRejectedWithTheLine) {
  const auto expect_error = [](const std::string& text, const std::string& what) {
    const std::string path = temp_path("bad_wind.csv");
    write_file(path, text);
    try {
      read_wind_csv(path);
      ADD_FAILURE() << "accepted: " << text;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  expect_error("", "no header");
  expect_error("altitude_m,v_north,v_east\n0,1,2\n", "expected the header");
  expect_error("altitude_m,v_north,v_east,v_down\n0,1,2,3\n2000,1,x,3\n", ":3: field 3");
  expect_error("altitude_m,v_north,v_east,v_down\n0,1,2,3\n2000,1,2\n", ":3: expected 4 fields");
  expect_error("altitude_m,v_north,v_east,v_down\n0,1,2,3\n0,1,2,3\n", ":3: altitude_m not strictly increasing");
  expect_error("altitude_m,v_north,v_east,v_down\n0,1,2,3\n", "at least 2 samples");
  expect_error("altitude_m,v_north,v_east,v_down\n0,1,2,3\n1,nan,2,3\n", "not a finite number");
  EXPECT_THROW(read_wind_csv(temp_path("does_not_exist.csv")), std::runtime_error);
}

TEST(WindFile, CommentsAndBlanksIgnored) {
  const std::string path = temp_path("wind_comments.csv");
  write_file(path, "# a profile\n\naltitude_m, v_north, v_east, v_down\r\n0, 1, 2, 3\r\n# x\n2000,4,5,6\n");
  const WindSamples w = read_wind_csv(path);
  ASSERT_EQ(w.size(), 2u);
  EXPECT_EQ(w.v[2][1], 6.0);
}

}  // namespace
}  // namespace taylorc::reentry

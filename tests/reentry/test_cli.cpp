// The `reentry` executable: reports, determinism, files, and one-line
// errors with a non-zero exit code for bad input.
#include <gtest/gtest.h>
#include <unistd.h>

#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

namespace {

struct Result {
  int rc = -1;
  std::string out, err;
};

// Per process: ctest runs the tests of this file in parallel processes.
std::string temp(const std::string& name) {
  return std::string(::testing::TempDir()) + "/reentry_cli_" + std::to_string(::getpid()) + "_" + name;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

Result run(const std::string& args) {
  const std::string out = temp("stdout.txt"), err = temp("stderr.txt");
  const std::string cmd = std::string("TAYLORC_MODELS_DIR=") + TAYLORC_MODELS_DIR + " " + REENTRY_EXE + " " + args +
                          " > " + out + " 2> " + err;
  const int status = std::system(cmd.c_str());
  Result r;
  r.rc = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

int lines(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

// code -1: any non-zero exit code.
void expect_error(const std::string& args, const std::string& what, int code = -1) {
  const Result r = run(args);
  EXPECT_NE(r.rc, 0) << args;
  if (code >= 0) {
    EXPECT_EQ(r.rc, code) << args;
  }
  EXPECT_EQ(lines(r.err), 1) << args << "\n" << r.err;
  EXPECT_NE(r.err.find(what), std::string::npos) << args << "\n" << r.err;
  EXPECT_TRUE(r.out.empty()) << args << "\n" << r.out;
}

TEST(Cli, SimulateJsonHasTheReportKeys) {
  const Result r = run("simulate --backend cpp --json");
  ASSERT_EQ(r.rc, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* k : {"outcome", "t", "state", "H", "mach", "d", "alpha_nodes_deg", "sigma_nodes_deg",
                        "bank_reversals", "max", "violations", "steps", "gstops", "events"})
    EXPECT_TRUE(j.contains(k)) << k;
  for (const char* k : {"r", "tau", "delta", "V", "gamma", "chi", "Q"}) EXPECT_TRUE(j["state"].contains(k)) << k;
  for (const char* k : {"q_c", "n_g", "q_bar"}) {
    ASSERT_TRUE(j["max"].contains(k)) << k;
    EXPECT_EQ(j["max"][k].size(), 2u);
  }
  EXPECT_EQ(j["outcome"], "taem");
  EXPECT_TRUE(j["violations"].empty());
  EXPECT_EQ(j["alpha_nodes_deg"].size(), 6u);
  EXPECT_GE(j["bank_reversals"].size(), 2u);
}

TEST(Cli, JsonIsDeterministic) {
  const Result a = run("simulate --backend jit --wind-seed 3 --json"),
               b = run("simulate --backend jit --wind-seed 3 --json");
  ASSERT_EQ(a.rc, 0) << a.err;
  EXPECT_EQ(a.out, b.out);
}

TEST(Cli, ExportedWindReproducesTheRun) {
  const std::string w = temp("wind4.csv");
  const Result a = run("simulate --backend cpp --wind-seed 4 --json --export-wind " + w);
  const Result b = run("simulate --backend cpp --wind-file " + w + " --json");
  ASSERT_EQ(a.rc, 0) << a.err;
  ASSERT_EQ(b.rc, 0) << b.err;
  auto ja = nlohmann::json::parse(a.out), jb = nlohmann::json::parse(b.out);
  ja.erase("wind");
  jb.erase("wind");
  EXPECT_EQ(ja.dump(), jb.dump());
}

TEST(Cli, SummaryAndCsv) {
  const std::string csv = temp("traj.csv");
  const Result r = run("simulate --backend cpp --csv " + csv + " --csv-dt 10");
  ASSERT_EQ(r.rc, 0) << r.err;
  for (const char* k : {"outcome: taem", "bank reversals:", "maxima:", "violations: none"})
    EXPECT_NE(r.out.find(k), std::string::npos) << k << "\n" << r.out;
  const std::string text = slurp(csv);
  EXPECT_EQ(text.substr(0, text.find('\n')), "t,H,tau,delta,V,gamma,chi,Mach,alpha,sigma,q_c,n_g,q_bar,d,Q");
  EXPECT_GT(lines(text), 100);
}

TEST(Cli, WindCommandWritesItsFiles) {
  const std::string s = temp("w_samples.csv"), f = temp("w_fine.csv"), e = temp("w_export.csv");
  const Result r = run("wind --seed 2 --csv " + s + " --fine " + f + " --export " + e + " --coeffs " + temp("w_coef"));
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_EQ(lines(slurp(s)), 77);
  EXPECT_EQ(lines(slurp(f)), 1502);
  EXPECT_EQ(lines(slurp(e)), 77);
  EXPECT_EQ(lines(slurp(temp("w_coef") + "_east.csv")), 77);  // header + 75 segments + last knot
}

TEST(Cli, BadInputIsOneLineAndNonZero) {
  expect_error("simulate --backend cpp --alpha 30,30,30,30,30", "--alpha: expected 6");
  expect_error("simulate --backend cpp --alpha 30,30,30,30,30,50", "alpha node 6");
  expect_error("simulate --backend cpp --alpha 30,30,30,30,30,abc", "is not a number");
  expect_error("simulate --backend cpp --sigma 30,30,30,30,30,-5", "sigma node 6");
  expect_error("simulate --backend cpp --sigma 0,0,0,0,0,91", "outside [0, 90]");
  expect_error("simulate --backend cpp --wind-file " + temp("missing.csv"), "cannot read");
  const std::string bad = temp("bad.csv");
  std::ofstream(bad) << "altitude_m,v_north,v_east,v_down\n0,1,2,3\n2000,1,2\n";
  expect_error("simulate --backend cpp --wind-file " + bad, ":3: expected 4 fields");
  expect_error("simulate --backend cpp --wind-seed 1 --wind-file " + bad, "exclude each other");
  expect_error("simulate --backend cpp --export-wind " + temp("x.csv"), "--export-wind needs");
  expect_error("simulate --models /nonexistent --backend jit", "horus.ode");
}

TEST(Cli, SimulateIntegratorJsonHasTheRungeKuttaKeys) {
  const Result r = run("simulate --backend cpp --integrator rkf56 --json");
  ASSERT_EQ(r.rc, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* k : {"integrator", "rejected_steps", "rhs_calls", "outcome", "steps"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_EQ(j["integrator"], "rkf56");
  EXPECT_GT(j["rhs_calls"].get<long long>(), j["steps"].get<long long>());
  EXPECT_GE(j["rejected_steps"].get<long long>(), 0);
  // The Taylor report has no Runge-Kutta counts.
  const Result t = run("simulate --backend cpp --integrator tsi --json");
  ASSERT_EQ(t.rc, 0) << t.err;
  const auto jt = nlohmann::json::parse(t.out);
  EXPECT_EQ(jt["integrator"], "tsi");
  EXPECT_FALSE(jt.contains("rhs_calls"));
}

TEST(Cli, SimulateCartesianReachesTaem) {
  const Result r = run("simulate --backend cpp --cartesian --integrator rkf56-gstop --json");
  ASSERT_EQ(r.rc, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["model"], "horus_cartesian");
  EXPECT_EQ(j["outcome"], "taem");
  EXPECT_NEAR(j["H"].get<double>(), 27500, 1);
}

TEST(Cli, CompareJsonHasTheTablesKeys) {
  const Result r = run("compare --seeds 1 --json --no-figure");
  ASSERT_EQ(r.rc, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* k : {"tol", "alpha_nodes_deg", "sigma_nodes_deg", "reference", "cases"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_FALSE(j.contains("figure"));
  EXPECT_EQ(j["tol"], 1e-14);
  EXPECT_EQ(j["reference"]["precision"], "long-double");
  ASSERT_EQ(j["cases"].size(), 2u);
  EXPECT_EQ(j["cases"][0]["name"], "no wind");
  EXPECT_TRUE(j["cases"][0]["wind_seed"].is_null());
  EXPECT_EQ(j["cases"][1]["wind_seed"], 1);
  for (const auto& c : j["cases"]) {
    for (const char* k : {"name", "wind_seed", "tsi", "rkf56", "rkf56_gstop", "rkf56_vs_tsi", "rkf56_gstop_vs_tsi",
                          "reference", "tsi_vs_reference", "rkf56_gstop_vs_reference", "rkf56_vs_reference"})
      EXPECT_TRUE(c.contains(k)) << k;
    for (const char* k : {"outcome", "t", "H", "tau", "delta", "V_G", "Q"}) EXPECT_TRUE(c["tsi"].contains(k)) << k;
    for (const char* k : {"H", "tau", "delta", "V_G", "Q"}) {
      EXPECT_LT(std::fabs(c["rkf56_gstop_vs_tsi"][k].get<double>()), 1e-10) << k;
      EXPECT_LT(std::fabs(c["tsi_vs_reference"][k].get<double>()), 1e-11) << k;
    }
  }
}

TEST(Cli, CompareWritesTheFigureCsvAndItsMarks) {
  const std::string csv = temp("fig4.csv"), marks = temp("fig4_marks.csv");
  const Result r = run("compare --seeds '' --reference none --csv " + csv);
  ASSERT_EQ(r.rc, 0) << r.err;
  for (const char* k : {"Table 3", "Table 4", "Fig. 4", "at the last grid time", "at the terminal event"})
    EXPECT_NE(r.out.find(k), std::string::npos) << k << "\n" << r.out;
  const std::string text = slurp(csv), m = slurp(marks);
  EXPECT_EQ(text.substr(0, text.find('\n')), "t,H,V,dH_rkf56,dV_rkf56,dH_rkf56_gstop,dV_rkf56_gstop");
  EXPECT_GT(lines(text), 500);  // every 2 s to ~1190 s
  EXPECT_EQ(m.substr(0, m.find('\n')), "t,kind,what");
  EXPECT_NE(m.find(",gstop,\"H = 120000 (piecewise 0)\""), std::string::npos) << m;
  EXPECT_NE(m.find(",reversal,\"bank reversal\""), std::string::npos) << m;
  EXPECT_GT(lines(m), 20);
}

TEST(Cli, IntegratorAndCompareErrors) {
  expect_error("simulate --backend cpp --cartesian --wind-seed 1", "--cartesian flies the model without wind", 2);
  expect_error("simulate --backend cpp --integrator rkf56 --order 10", "--order is the Taylor order", 2);
  expect_error("simulate --backend cpp --integrator dopri5 --tol 1e-20", "below the rounding unit of double", 2);
  expect_error("compare --seeds 1,x", "--seeds: 'x' is not a seed", 2);
  expect_error("compare --figure-dt 0", "--figure-dt: must be > 0, got 0", 2);
  expect_error("compare --no-figure --csv " + temp("nofig.csv"), "not with --no-figure", 2);
  expect_error("compare --reference-tol 1e-30", "below 10 x the rounding unit of long-double", 2);
  // CLI11's own checks.
  const Result r = run("compare --reference xyz");
  EXPECT_NE(r.rc, 0);
  EXPECT_NE(r.err.find("--reference"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
  const Result s = run("simulate --integrator euler");
  EXPECT_NE(s.rc, 0);
  EXPECT_NE(s.err.find("--integrator"), std::string::npos) << s.err;
}

// Numeric options: one line naming the option and the rule, exit 2, before
// any kernel is loaded (no 309-digit ranges, no silent runs at tolerances
// below the rounding unit of double, no grids that fill the memory).
TEST(Cli, NumericOptionsAreChecked) {
  expect_error("simulate --tol 0", "--tol: must be > 0, got 0", 2);
  expect_error("simulate --tol -1e-8", "--tol: must be > 0", 2);
  expect_error("simulate --tol nan", "--tol: must be a finite number", 2);
  expect_error("simulate --tol 1e-30", "--tol: 1e-30 is below the rounding unit of double (1.11e-16)", 2);
  expect_error("simulate --csv-dt 0", "--csv-dt: must be > 0", 2);
  expect_error("simulate --csv " + temp("grid.csv") + " --csv-dt 1e-300", "--csv-dt 1e-300 gives", 2);
  expect_error("simulate --t-max inf", "--t-max: must be a finite number", 2);
  expect_error("simulate --wind-corr-km 0", "--wind-corr-km: must be > 0", 2);
  expect_error("compare --tol 0", "--tol: must be > 0", 2);
  expect_error("compare --figure-tol 1e-17", "--figure-tol: 1e-17 is below the rounding unit", 2);
  expect_error("compare --reference-tol -1", "--reference-tol: must be >= 0", 2);
  expect_error("bench --tols 1e-8,0", "--tols: must be > 0, got 0", 2);
  expect_error("bench --tols 1e-8,1e-20", "--tols: 1e-20 is below the rounding unit", 2);
  expect_error("bench --min-runs 0", "--min-runs: must be > 0", 2);
  expect_error("bench --min-time -1", "--min-time: must be >= 0", 2);
  expect_error("wind --fine " + temp("fine.csv") + " --fine-dz 0", "--fine-dz: must be > 0", 2);
  expect_error("wind --fine " + temp("fine.csv") + " --fine-dz 1e-300", "--fine-dz 1e-300 gives", 2);
  expect_error("optimize --tol 0", "--tol: must be > 0", 2);
  expect_error("optimize --max-evals 0", "--max-evals: must be > 0", 2);
  expect_error("optimize --margin -0.1", "--margin: must be >= 0", 2);
  // Any digit run as long as DBL_MAX's would be CLI11's range message.
  const Result r = run("simulate --tol 0");
  EXPECT_EQ(r.err.find("000000000000"), std::string::npos) << r.err;
  // The rounding unit itself is a (hard) tolerance, not an error.
  EXPECT_EQ(run("simulate --backend cpp --tol 2e-16").rc, 0);
}

TEST(Cli, ParseErrorsAreNonZero) {
  const Result r = run("simulate --tol -1");
  EXPECT_NE(r.rc, 0);
  const Result s = run("simulate --backend fortran");
  EXPECT_NE(s.rc, 0);
  const Result t = run("");
  EXPECT_NE(t.rc, 0);
}

}  // namespace

namespace {

// `reentry bench`: one row per (backend, wind, tol, integrator, model), the
// ratio table with the paper's value in brackets, the rows as JSON.
TEST(Cli, BenchRowsRatiosAndJson) {
  const std::string json = temp("bench.json");
  const Result r =
      run("bench --backends cpp --winds none --tols 1e-8 --integrators tsi,rkf56,dopri5 --min-time 0 "
          "--min-runs 1 --json " +
          json);
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.out.find("rkf56(cart)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("rkf56 "), std::string::npos);
  EXPECT_NE(r.out.find("[3.09]"), std::string::npos) << "the paper's Table 5 ratio at 1e-8, no wind\n" << r.out;
  const auto rows = nlohmann::json::parse(slurp(json));
  ASSERT_EQ(rows.size(), 5u);  // tsi; rkf56 spherical, Cartesian; dopri5 spherical, Cartesian
  int cartesian = 0;
  for (const auto& row : rows) {
    EXPECT_EQ(row["outcome"], "taem") << row.dump();
    EXPECT_GT(row["us_per_trajectory_bare"].get<double>(), 0.0);
    cartesian += row["model"] == "horus_cartesian";
    if (row["integrator"] != "tsi") {  // at least 6 right-hand sides per accepted step (dopri5, FSAL; RKF5(6): 8)
      EXPECT_GE(row["rhs_calls"].get<int>(), 6 * row["steps"].get<int>()) << row.dump();
    }
  }
  EXPECT_EQ(cartesian, 2);
  expect_error("bench --integrators euler", "unknown integrator 'euler'", 2);
}

}  // namespace

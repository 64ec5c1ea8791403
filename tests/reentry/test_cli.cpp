// The `reentry` executable: reports, determinism, files, and one-line
// errors with a non-zero exit code for bad input.
#include <gtest/gtest.h>
#include <unistd.h>

#include <sys/wait.h>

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

void expect_error(const std::string& args, const std::string& what) {
  const Result r = run(args);
  EXPECT_NE(r.rc, 0) << args;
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
  const Result a = run("simulate --backend jit --wind-seed 3 --json"), b = run("simulate --backend jit --wind-seed 3 --json");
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

TEST(Cli, ParseErrorsAreNonZero) {
  const Result r = run("simulate --tol -1");
  EXPECT_NE(r.rc, 0);
  const Result s = run("simulate --backend fortran");
  EXPECT_NE(s.rc, 0);
  const Result t = run("");
  EXPECT_NE(t.rc, 0);
}

}  // namespace

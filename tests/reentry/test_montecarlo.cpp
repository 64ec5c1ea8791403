// reentry montecarlo / tables / workprecision from the command line:
// determinism over thread counts, a row re-flown alone with `simulate`,
// the summary against the rows, failing flights, Ctrl-C, Table 2's optimum,
// one-line errors.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>

#include "apps/reentry/campaign_csv.hpp"
#include "tests/reentry/cli_run.hpp"

namespace taylorc::reentry {
namespace {

using testing::count_lines;
using testing::read_text;
using testing::run_reentry;
using testing::temp_path;
using testing::without_time_column;

const std::string kFast = " --backend cpp --tol 1e-6 --progress off";

TEST(MonteCarlo, TheFileDoesNotDependOnTheThreadCount) {
  const std::string a = temp_path("t1.csv"), b = temp_path("t2.csv"), c = temp_path("t2c.csv");
  ASSERT_EQ(run_reentry("montecarlo --n 16 --seed 7 --wind --threads 1 --out " + a + kFast).rc, 0);
  ASSERT_EQ(run_reentry("montecarlo --n 16 --seed 7 --wind --threads 2 --out " + b + kFast).rc, 0);
  ASSERT_EQ(run_reentry("montecarlo --n 16 --seed 7 --wind --threads 2 --chunk 3 --out " + c + kFast).rc, 0);
  const std::string ta = read_text(a);
  EXPECT_EQ(count_lines(ta), 17);
  EXPECT_EQ(without_time_column(ta), without_time_column(read_text(b)));
  EXPECT_EQ(without_time_column(ta), without_time_column(read_text(c)));
  EXPECT_NE(ta, without_time_column(ta));  // the column removed was there
  // Another seed: other trajectories.
  const std::string d = temp_path("s8.csv");
  ASSERT_EQ(run_reentry("montecarlo --n 16 --seed 8 --wind --threads 2 --out " + d + kFast).rc, 0);
  EXPECT_NE(without_time_column(ta), without_time_column(read_text(d)));
}

std::string nodes(const std::array<double, 6>& v) {
  std::string s;
  char buf[40];
  for (std::size_t i = 0; i < 6; ++i) {
    std::snprintf(buf, sizeof buf, "%s%.17g", i ? "," : "", v[i]);
    s += buf;
  }
  return s;
}

void expect_refly_matches(const std::string& options, const std::string& simulate_options) {
  const std::string csv = temp_path("refly.csv");
  const auto mc = run_reentry("montecarlo --n 6 --seed 11 --threads 2 --out " + csv + " " + options);
  ASSERT_EQ(mc.rc, 0) << mc.err;
  const CampaignFile f = read_campaign_csv(csv);
  ASSERT_EQ(f.rows.size(), 6u);
  for (const std::size_t k : {std::size_t{0}, std::size_t{5}}) {
    const CampaignRow& row = f.rows[k];
    std::string args =
        "simulate --json --alpha " + nodes(row.alpha_deg) + " --sigma " + nodes(row.sigma_deg) + " " + simulate_options;
    if (row.wind_seed >= 0) args += " --wind-seed " + std::to_string(row.wind_seed);
    const auto sim = run_reentry(args);
    ASSERT_EQ(sim.rc, 0) << args << "\n" << sim.err;
    const auto j = nlohmann::json::parse(sim.out);
    EXPECT_EQ(j["outcome"], row.outcome);
    EXPECT_EQ(j["status"], row.status);
    // Bit for bit: %.17g and JSON's shortest round trip are the same doubles.
    EXPECT_EQ(j["t"].get<double>(), row.t);
    EXPECT_EQ(j["H"].get<double>(), row.H);
    EXPECT_EQ(j["mach"].get<double>(), row.mach);
    EXPECT_EQ(j["d_deg"].get<double>(), row.d_deg);
    const char* names[7] = {"r", "tau", "delta", "V", "gamma", "chi", "Q"};
    for (int i = 0; i < 7; ++i) EXPECT_EQ(j["state"][names[i]].get<double>(), row.state[static_cast<std::size_t>(i)]);
    EXPECT_EQ(j["max"]["q_c"][0].get<double>(), row.q_c_max);
    EXPECT_EQ(j["max"]["n_g"][0].get<double>(), row.n_g_max);
    EXPECT_EQ(j["max"]["q_bar"][0].get<double>(), row.q_bar_max);
    EXPECT_EQ(j["steps"].get<std::int64_t>(), row.steps);
    EXPECT_EQ(j["gstops"]["piecewise"].get<std::int64_t>() + j["gstops"]["table"].get<std::int64_t>(), row.gstops);
    EXPECT_EQ(static_cast<std::int64_t>(j["violations"].size()), row.violations);
  }
}

TEST(MonteCarlo, ARowReFliesBitForBitWithSimulate) {
  expect_refly_matches("--wind --backend cpp --tol 1e-8", "--backend cpp --tol 1e-8");
  expect_refly_matches("--controls uniform --backend cpp --tol 1e-7 --order 9", "--backend cpp --tol 1e-7 --order 9");
  expect_refly_matches("--integrator rkf56-gstop --backend cpp --tol 1e-7",
                       "--integrator rkf56-gstop --backend cpp --tol 1e-7");
}

TEST(MonteCarlo, ARowReFliesWithTheJit) {
  expect_refly_matches("--backend jit --tol 1e-9", "--backend jit --tol 1e-9");
}

TEST(MonteCarlo, SummaryCountsAreTheRows) {
  const std::string csv = temp_path("sum.csv"), js = temp_path("sum.json");
  const auto r = run_reentry("montecarlo --n 24 --seed 3 --controls uniform --threads 2 --out " + csv + " --summary " +
                             js + kFast);
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_EQ(count_lines(r.out), 1) << r.out;  // the one-line summary
  const CampaignFile f = read_campaign_csv(csv);
  const auto j = nlohmann::json::parse(read_text(js));
  ASSERT_EQ(f.rows.size(), 24u);
  EXPECT_EQ(j["n"], 24);
  EXPECT_EQ(j["rows"], 24);
  std::map<std::string, int> outcomes;
  int qc = 0, terminal = 0;
  double cpu_us = 0, t_max = -1, t_sum = 0;
  for (const CampaignRow& row : f.rows) {
    ++outcomes[row.outcome];
    qc += row.q_c_max > 5.3e5;
    cpu_us += row.cpu_us;
    if (row.status == "stopped") {
      ++terminal;
      t_max = std::max(t_max, row.t);
      t_sum += row.t;
    }
  }
  int sum = 0;
  for (const auto& [name, count] : j["outcomes"].items()) {
    EXPECT_EQ(count.get<int>(), outcomes[name]) << name;
    sum += count.get<int>();
  }
  EXPECT_EQ(sum, 24);
  EXPECT_EQ(j["terminal"].get<int>(), terminal);
  EXPECT_EQ(j["violations"]["q_c"].get<int>(), qc);
  EXPECT_GT(outcomes.size(), 1u);  // uniform controls: more than one way to end
  EXPECT_NEAR(j["cpu_s"].get<double>(), cpu_us * 1e-6, 1e-9);
  EXPECT_EQ(j["quantities"]["t"]["max"].get<double>(), t_max);
  EXPECT_NEAR(j["quantities"]["t"]["mean"].get<double>(), t_sum / terminal, 1e-9 * t_max);
  for (const char* k : {"seed", "options", "statuses", "wall_s", "trajectories_per_s", "threads"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_EQ(j["threads"], 2);
  EXPECT_EQ(j["batch"], 1);  // the generated C++ has no batch kernels
  for (const char* k : {"mean", "std", "min", "max", "p5", "p50", "p95"}) EXPECT_TRUE(j["quantities"]["Q"].contains(k));
}

TEST(MonteCarlo, FailingFlightsAreRowsAndTheCampaignGoesOn) {
  // A time bound inside the flights: every one ends on it (not a model event).
  const std::string csv = temp_path("fail.csv"), js = temp_path("fail.json");
  auto r = run_reentry("montecarlo --n 8 --t-max 300 --out " + csv + " --summary " + js + kFast);
  ASSERT_EQ(r.rc, 0) << r.err;
  CampaignFile f = read_campaign_csv(csv);
  ASSERT_EQ(f.rows.size(), 8u);
  for (const CampaignRow& row : f.rows) {
    EXPECT_EQ(row.outcome, "t_max");
    EXPECT_NEAR(row.t, 300.0, 1e-9);
  }
  EXPECT_EQ(nlohmann::json::parse(read_text(js))["failed"], 8);
  // A method that refuses the tolerance throws in every flight: rows with the error.
  r = run_reentry("montecarlo --n 5 --integrator dopri5 --tol 1e-19 --backend cpp --progress off --out " + csv);
  ASSERT_EQ(r.rc, 0) << r.err;
  f = read_campaign_csv(csv);
  ASSERT_EQ(f.rows.size(), 5u);
  for (const CampaignRow& row : f.rows) {
    EXPECT_EQ(row.outcome, "error");
    EXPECT_NE(row.status.find("tolerance"), std::string::npos) << row.status;
  }
}

TEST(MonteCarlo, InterruptLeavesAValidFile) {
  const std::string csv = temp_path("int.csv"), js = temp_path("int.json");
  // SIGINT after 1.5 s of a campaign that takes far longer.
  const auto r = run_reentry("montecarlo --n 200000 --threads 2 --out " + csv + " --summary " + js + kFast,
                             "timeout --preserve-status -s INT 1.5");
  EXPECT_EQ(r.rc, 130) << r.err;
  const CampaignFile f = read_campaign_csv(csv);
  EXPECT_FALSE(f.torn_tail);
  ASSERT_GT(f.rows.size(), 0u);
  EXPECT_LT(f.rows.size(), 200000u);
  for (std::size_t i = 0; i < f.rows.size(); ++i) ASSERT_EQ(f.rows[i].index, static_cast<std::int64_t>(i));
  const auto j = nlohmann::json::parse(read_text(js));
  EXPECT_EQ(j["interrupted"], true);
  EXPECT_EQ(j["rows"].get<std::size_t>(), f.rows.size());
}

TEST(MonteCarlo, ProgressBarOnRequest) {
  const auto r = run_reentry("montecarlo --n 4 --backend cpp --tol 1e-6 --progress on");
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.err.find("4/4"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("/s"), std::string::npos) << r.err;
  const auto off = run_reentry("montecarlo --n 4" + kFast);
  EXPECT_TRUE(off.err.empty()) << off.err;
}

void expect_one_line_error(const std::string& args, const std::string& what) {
  const auto r = run_reentry(args);
  EXPECT_EQ(r.rc, 2) << args << "\n" << r.err;
  EXPECT_EQ(count_lines(r.err), 1) << args << "\n" << r.err;
  EXPECT_NE(r.err.find(what), std::string::npos) << args << "\n" << r.err;
}

TEST(MonteCarlo, BadOptionsAreOneLineErrors) {
  expect_one_line_error("montecarlo --n 0", "--n must be >= 1");
  expect_one_line_error("montecarlo --n 5 --tol 0", "--tol must be > 0");
  expect_one_line_error("montecarlo --n 5 --tol -1e-3", "--tol must be > 0");
  expect_one_line_error("montecarlo --n 5 --alpha-spread -1", "--alpha-spread");
  expect_one_line_error("montecarlo --n 5 --controls random", "--controls");
  expect_one_line_error("montecarlo --n 5 --integrator euler", "integrator");
  expect_one_line_error("montecarlo --n 5 --backend gpu", "backend");
  expect_one_line_error("montecarlo --n 5 --wind --no-wind", "exclude");
  expect_one_line_error("montecarlo --n 5 --wind --cartesian", "without wind");
  expect_one_line_error("montecarlo --n 5 --order 9 --integrator rkf56", "--order");
  expect_one_line_error("montecarlo --n 5 --threads -2", "--threads");
  expect_one_line_error("montecarlo --n 5 --progress sometimes", "--progress");
  expect_one_line_error("montecarlo --n 5 --backend cpp --out /nonexistent-dir/x.csv", "cannot write");
  expect_one_line_error("tables --n 2 --orders 9-3", "--orders");
  expect_one_line_error("tables --n 2 --tols 1e-6,abc", "--tols");
  expect_one_line_error("tables --n 2 --winds none,gusty", "--winds");
  expect_one_line_error("tables --n 2 --jit-shape rolled", "--jit-shape");
  expect_one_line_error("workprecision --n 2 --methods tsi-cpp,euler", "--methods");
}

TEST(Tables, TheOptimalOrderIsTheSweepsFastest) {
  const std::string js = temp_path("tables.json"), md = temp_path("tables.md");
  const auto r = run_reentry(
      "tables --n 3 --tols 1e-6,1e-9 --orders 6-9 --winds none,random --threads 2 --jit-shape compact --json " + js +
      " --markdown " + md + " --progress off");
  ASSERT_EQ(r.rc, 0) << r.err;
  const auto j = nlohmann::json::parse(read_text(js));
  EXPECT_EQ(j["n"], 3);
  ASSERT_EQ(j["table2"].size(), 4u);         // 2 tolerances x 2 wind cases
  ASSERT_EQ(j["table2_sweep"].size(), 16u);  // x 4 orders
  for (const auto& best : j["table2"]) {
    double fastest = 1e300;
    int order = 0, cells = 0;
    for (const auto& c : j["table2_sweep"])
      if (c["eps"] == best["eps"] && c["wind"] == best["wind"]) {
        ++cells;
        EXPECT_GT(c["cpu_s"].get<double>(), 0.0);
        if (c["cpu_s"].get<double>() < fastest) {
          fastest = c["cpu_s"].get<double>();
          order = c["order"].get<int>();
        }
      }
    EXPECT_EQ(cells, 4);
    EXPECT_EQ(best["order"].get<int>(), order);
    EXPECT_EQ(best["cpu_s"].get<double>(), fastest);
  }
  for (const char* t : {"table5", "table6"}) {
    ASSERT_EQ(j[t].size(), 4u) << t;
    for (const auto& row : j[t]) {
      EXPECT_NEAR(row["ratio"].get<double>(), row["rkf_cpu_s"].get<double>() / row["tsi_cpu_s"].get<double>(), 1e-12);
      if (row["wind"] == "none") {  // the faster of Cartesian and spherical
        EXPECT_EQ(row["rkf_cpu_s"].get<double>(),
                  std::min(row["cartesian_cpu_s"].get<double>(), row["spherical_cpu_s"].get<double>()));
      }
    }
  }
  const std::string text = read_text(md);
  EXPECT_NE(text.find("Table 2"), std::string::npos);
  EXPECT_NE(text.find("| 1e-06 | none |"), std::string::npos) << text;
  EXPECT_NE(text.find("1.785"), std::string::npos) << text;  // the paper's Table 2 time at 1e-6
}

// The flights' outcomes of every cell (the times differ from run to run).
std::vector<std::string> cell_outcomes(const nlohmann::json& j) {
  std::vector<std::string> out;
  for (const char* key : {"table2_sweep", "extras"})
    for (const auto& c : j[key])
      out.push_back(c["method"].get<std::string>() + c["model"].get<std::string>() +
                    std::to_string(c["eps"].get<double>()) + "/" + std::to_string(c["order"].get<int>()) + ":" +
                    std::to_string(c["terminal"].get<int>()) + "," + std::to_string(c["taem"].get<int>()));
  return out;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

TEST(Tables, ACheckpointCutMidLineResumesToTheSameTables) {
  const std::string grid =
      "tables --n 4 --chunk 2 --tols 1e-6 --orders 7-8 --winds none,random --threads 2 --progress off "
      "--jit-shape compact";
  const std::string full = temp_path("tables_full.json"), ck = temp_path("tables.ck");
  std::filesystem::remove(ck);
  auto r = run_reentry(grid + " --checkpoint " + ck + " --json " + full);
  ASSERT_EQ(r.rc, 0) << r.err;
  const std::vector<std::string> lines = lines_of(read_text(ck));
  ASSERT_EQ(lines.size(), 5u);  // the header, 2 chunks x 2 wind cases
  EXPECT_NE(lines[1].find("\"wind\":\"none\",\"first\":0"), std::string::npos) << lines[1];
  EXPECT_NE(lines[2].find("\"wind\":\"random\",\"first\":0"), std::string::npos) << lines[2];  // chunk-major

  // A run killed while it wrote its third chunk.
  {
    std::ofstream cut(ck, std::ios::trunc);
    cut << lines[0] << '\n' << lines[1] << '\n' << lines[2] << '\n' << lines[3].substr(0, lines[3].size() / 2);
  }
  r = run_reentry(grid + " --checkpoint " + ck);
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("exists"), std::string::npos) << r.err;
  // The tables of what it holds, read only: the torn line stays for the run that appends.
  const std::string partial = temp_path("tables_partial.json"), cut_text = read_text(ck);
  r = run_reentry(grid + " --checkpoint " + ck + " --resume --no-flights --json " + partial);
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_EQ(read_text(ck), cut_text);
  const auto p = nlohmann::json::parse(read_text(partial));
  EXPECT_EQ(p["n"], 2);
  EXPECT_FALSE(p["complete"].get<bool>());
  EXPECT_EQ(p["n_requested"], 4);
  const std::string resumed = temp_path("tables_resumed.json");
  r = run_reentry(grid + " --checkpoint " + ck + " --resume --json " + resumed);
  ASSERT_EQ(r.rc, 0) << r.err;
  const std::vector<std::string> after = lines_of(read_text(ck));
  ASSERT_EQ(after.size(), 5u);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(after[i], lines[i]) << i;  // kept as they were
  const auto a = nlohmann::json::parse(read_text(full)), b = nlohmann::json::parse(read_text(resumed));
  EXPECT_EQ(b["n"], 4);
  EXPECT_TRUE(b["complete"].get<bool>());
  EXPECT_EQ(cell_outcomes(a), cell_outcomes(b));

  // Other options than the checkpoint's: refused, naming them.
  r = run_reentry("tables --n 4 --chunk 2 --tols 1e-7 --orders 7-8 --progress off --jit-shape compact --checkpoint " +
                  ck + " --resume");
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("other options"), std::string::npos) << r.err;
  r = run_reentry("tables --n 4 --resume --progress off");
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("--checkpoint"), std::string::npos) << r.err;
}

// The JSON tables of `grid` run with options `a`, then with options `b`.
std::pair<nlohmann::json, nlohmann::json> tables_of(const std::string& grid, const std::string& a,
                                                    const std::string& b) {
  std::pair<nlohmann::json, nlohmann::json> out;
  for (int i = 0; i < 2; ++i) {
    const std::string js = temp_path(i == 0 ? "tables_a.json" : "tables_b.json");
    const auto r = run_reentry(grid + (i == 0 ? a : b) + " --json " + js);
    EXPECT_EQ(r.rc, 0) << r.err;
    (i == 0 ? out.first : out.second) = r.rc == 0 ? nlohmann::json::parse(read_text(js)) : nlohmann::json::object();
  }
  return out;
}

// --jit-shape auto: a kernel per order (unrolled at order 7); every flight
// ends as with the compact kernel for every order (the shapes agree bit for bit).
TEST(Tables, AKernelPerOrderFliesTheFlightsOfTheCompactKernel) {
  const std::string grid = "tables --n 3 --tols 1e-6 --orders 7-7 --winds none --no-extras --threads 2 --progress off";
  const auto [a, b] = tables_of(grid, " --jit-shape compact", "");
  EXPECT_EQ(a["jit_shape"], "compact");
  EXPECT_EQ(b["jit_shape"], "auto");
  EXPECT_EQ(cell_outcomes(a), cell_outcomes(b));
  for (const auto& c : b["table2_sweep"]) EXPECT_EQ(c["terminal"].get<int>(), 3);
}

// --batch 4: the Taylor cells in the lanes of a batch kernel; every flight
// ends as it does one at a time (the lanes are the scalar kernel bit for bit).
TEST(Tables, TaylorCellsInLanesEndAsOneAtATime) {
  const std::string grid =
      "tables --n 6 --chunk 3 --tols 1e-6 --orders 7-8 --winds none,random --threads 2 --progress off "
      "--jit-shape compact";
  const auto [a, b] = tables_of(grid, "", " --batch 4");
  EXPECT_EQ(a["batch"], 1);
  EXPECT_EQ(b["batch"], 4);
  EXPECT_EQ(cell_outcomes(a), cell_outcomes(b));
  for (const auto& c : b["table2_sweep"]) {
    EXPECT_GT(c["cpu_s"].get<double>(), 0.0);
    EXPECT_EQ(c["terminal"].get<int>(), 6);  // the comparison is not of failed flights
  }
  auto r = run_reentry(grid + " --batch 3");
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("--batch"), std::string::npos) << r.err;
  r = run_reentry(grid + " --backend cpp --batch 4");
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("--batch"), std::string::npos) << r.err;
}

TEST(WorkPrecision, ErrorsShrinkWithTheTolerance) {
  const std::string js = temp_path("wp.json");
  const auto r = run_reentry("workprecision --n 2 --tols 1e-6,1e-10 --methods tsi-cpp,rkf56-gstop --json " + js);
  ASSERT_EQ(r.rc, 0) << r.err;
  const auto j = nlohmann::json::parse(read_text(js));
  ASSERT_EQ(j["points"].size(), 4u);
  std::map<std::string, std::map<double, double>> err;
  for (const auto& p : j["points"]) {
    EXPECT_EQ(p["mismatched"], 0) << p.dump();
    EXPECT_GT(p["cpu_us"].get<double>(), 0.0);
    err[p["method"]][p["tol"]] = p["error_max"];
  }
  for (const char* m : {"tsi-cpp", "rkf56-gstop"}) {
    EXPECT_LT(err[m][1e-10], 1e-7) << m;  // against the long double reference
    EXPECT_LT(err[m][1e-10], err[m][1e-6]) << m;
  }
}

}  // namespace
}  // namespace taylorc::reentry

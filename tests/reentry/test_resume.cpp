// Campaigns that survive: kill -9 at random moments then --resume gives
// the file of an uninterrupted run; a torn last line is repaired; a resume
// with other options is refused; a full disk is a one-line error; under
// mpirun (2 ranks) the file is the single-process one.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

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

const std::string kCampaign = "montecarlo --seed 5 --wind --backend cpp --tol 1e-6 --progress off";

// The uninterrupted file of `n` trajectories (made once per n).
std::string uninterrupted(int n) {
  const std::string path = temp_path("whole" + std::to_string(n) + ".csv");
  if (!std::filesystem::exists(path)) {
    const auto r = run_reentry(kCampaign + " --n " + std::to_string(n) + " --threads 2 --out " + path);
    EXPECT_EQ(r.rc, 0) << r.err;
  }
  return without_time_column(read_text(path));
}

void remove_campaign(const std::string& out) {
  std::filesystem::remove(out);
  std::filesystem::remove(out + ".manifest.json");
}

TEST(Resume, KilledAtRandomMomentsThenResumedIsTheWholeFile) {
  const int n = 1000;
  const std::string out = temp_path("killed.csv");
  remove_campaign(out);
  const std::string args = kCampaign + " --n " + std::to_string(n) + " --threads 2 --chunk 5 --resume --out " + out;
  int killed_midway = 0;
  // kill -9 after 0.1, 0.2, 0.4, ... s (the machine's speed decides where
  // that falls) until two rounds were killed with part of the file written.
  double delay = 0.1;
  for (int round = 0; round < 9 && killed_midway < 2; ++round, delay *= 2) {
    const auto r = run_reentry(args, "timeout -s KILL " + std::to_string(delay));
    if (r.rc == 0) break;         // finished before the kill
    ASSERT_NE(r.rc, 2) << r.err;  // not an error of the program
    if (std::filesystem::exists(out)) {
      const CampaignFile f = read_campaign_csv(out);
      killed_midway += !f.rows.empty() && f.rows.size() < static_cast<std::size_t>(n);
      if (!f.rows.empty()) delay /= 2;  // stay in the middle of the campaign
    }
  }
  const auto last = run_reentry(args);
  ASSERT_EQ(last.rc, 0) << last.err;
  EXPECT_GE(killed_midway, 1) << "no round was killed in the middle of the campaign";
  EXPECT_EQ(without_time_column(read_text(out)), uninterrupted(n));
  // A resume of a complete campaign flies nothing and keeps the file.
  const std::string before = read_text(out);
  const auto again = run_reentry(args);
  ASSERT_EQ(again.rc, 0) << again.err;
  EXPECT_EQ(read_text(out), before);
}

TEST(Resume, ATornLastLineIsRepaired) {
  const int n = 60;
  const std::string out = temp_path("torn.csv");
  remove_campaign(out);
  ASSERT_EQ(run_reentry(kCampaign + " --n 60 --out " + out).rc, 0);
  const std::string whole = read_text(out);
  // Cut in the middle of a row (as a kill during a write would): 10 bytes
  // into the row after 3/5 of the file (the rows' lengths vary with their
  // cpu_us digits, so a fixed fraction can fall on a row's end).
  const std::size_t cut = whole.find('\n', whole.size() * 3 / 5) + 11;
  ASSERT_LT(cut, whole.size());
  ASSERT_NE(whole[cut - 1], '\n');
  std::filesystem::resize_file(out, cut);
  const std::string js = temp_path("torn.json");
  const auto r = run_reentry(kCampaign + " --n 60 --resume --out " + out + " --summary " + js);
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_EQ(without_time_column(read_text(out)), uninterrupted(n));
  const auto j = nlohmann::json::parse(read_text(js));
  EXPECT_EQ(j["rows"], 60);
  EXPECT_GT(j["resumed_rows"].get<int>(), 20);
  EXPECT_LT(j["resumed_rows"].get<int>(), 60);
}

TEST(Resume, OtherOptionsAreRefused) {
  const std::string out = temp_path("refuse.csv");
  remove_campaign(out);
  ASSERT_EQ(run_reentry(kCampaign + " --n 20 --out " + out).rc, 0);
  const std::string before = read_text(out);
  const std::string base = "montecarlo --backend cpp --progress off --resume --out " + out;
  for (const char* other :
       {"--seed 5 --wind --tol 1e-7 --n 20", "--seed 5 --wind --tol 1e-6 --n 21", "--seed 6 --wind --tol 1e-6 --n 20",
        "--seed 5 --tol 1e-6 --n 20", "--seed 5 --wind --tol 1e-6 --n 20 --integrator rkf56-gstop"}) {
    const auto r = run_reentry(base + " " + std::string(other));
    EXPECT_EQ(r.rc, 2) << other;
    EXPECT_EQ(count_lines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find("another campaign"), std::string::npos) << r.err;
  }
  EXPECT_EQ(read_text(out), before);  // untouched
  // A file without its manifest is not resumed either.
  std::filesystem::remove(out + ".manifest.json");
  const auto r = run_reentry(kCampaign + " --n 20 --resume --out " + out);
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("manifest"), std::string::npos) << r.err;
}

TEST(Resume, AFullDiskIsAOneLineError) {
  const auto r = run_reentry(kCampaign + " --n 20 --out /dev/full");
  EXPECT_EQ(r.rc, 2) << r.err;
  EXPECT_EQ(count_lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("/dev/full"), std::string::npos) << r.err;
}

#ifdef TAYLORC_MPIEXEC
std::string mpirun(int ranks) {
  return std::string("OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1 ") +
         TAYLORC_MPIEXEC + " -np " + std::to_string(ranks) + " --oversubscribe";
}

TEST(Mpi, TwoRanksWriteTheSingleProcessFile) {
  const std::string out = temp_path("mpi.csv"), js = temp_path("mpi.json");
  remove_campaign(out);
  const auto r = run_reentry(kCampaign + " --n 300 --threads 1 --chunk 7 --out " + out + " --summary " + js, mpirun(2));
  ASSERT_EQ(r.rc, 0) << r.out << r.err;
  EXPECT_EQ(count_lines(r.out), 1) << r.out;  // rank 0 alone reports
  EXPECT_EQ(without_time_column(read_text(out)), uninterrupted(300));
  const auto j = nlohmann::json::parse(read_text(js));
  EXPECT_EQ(j["ranks"], 2);
  EXPECT_EQ(j["threads_total"], 2);
  EXPECT_EQ(j["rows"], 300);
}

TEST(Mpi, KilledJobResumesUnderMpirun) {
  const std::string out = temp_path("mpikill.csv");
  remove_campaign(out);
  const std::string args = kCampaign + " --n 1000 --threads 1 --resume --out " + out;
  // kill -9 of the whole job (mpirun and its ranks: one process group).
  const std::string cmd = std::string("TAYLORC_MODELS_DIR=") + TAYLORC_MODELS_DIR + " setsid sh -c 'exec " + mpirun(2) +
                          " " + REENTRY_EXE + " " + args + " > /dev/null 2>&1' & pid=$!; sleep 0.8; " +
                          "kill -9 -- -$pid 2> /dev/null; wait $pid 2> /dev/null; sleep 0.2";
  (void)std::system(cmd.c_str());
  const auto r = run_reentry(args, mpirun(2));
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_EQ(without_time_column(read_text(out)), uninterrupted(1000));
}
#endif

}  // namespace
}  // namespace taylorc::reentry

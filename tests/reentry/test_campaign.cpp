// The pieces of a Monte Carlo campaign: the per-trajectory draws, the row
// format, the statistics, the ordered writer, the progress line.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <set>

#include "apps/reentry/campaign.hpp"
#include "apps/reentry/campaign_csv.hpp"
#include "apps/reentry/campaign_runner.hpp"
#include "apps/reentry/campaign_summary.hpp"
#include "apps/reentry/campaign_writer.hpp"
#include "apps/reentry/progress.hpp"
#include "tests/reentry/cli_run.hpp"

namespace taylorc::reentry {
namespace {

using testing::read_text;
using testing::temp_path;

TEST(CampaignDraw, DependsOnSeedAndIndexOnly) {
  CampaignOptions a, b;
  a.n = 10;
  b.n = 100000;  // another campaign size: the same trajectory i
  b.tol = 1e-6;
  for (std::int64_t i : {0, 1, 7, 9}) {
    const TrajectoryDraw x = draw_trajectory(a, i), y = draw_trajectory(b, i);
    EXPECT_EQ(x.profile.alpha_deg, y.profile.alpha_deg);
    EXPECT_EQ(x.profile.sigma_deg, y.profile.sigma_deg);
  }
  EXPECT_NE(draw_trajectory(a, 3).profile.alpha_deg, draw_trajectory(a, 4).profile.alpha_deg);
  CampaignOptions c = a;
  c.seed = 2;
  EXPECT_NE(draw_trajectory(a, 3).profile.sigma_deg, draw_trajectory(c, 3).profile.sigma_deg);
  EXPECT_NE(stream_seed(1, 0), stream_seed(1, 1));
  EXPECT_NE(stream_seed(1, 1), stream_seed(2, 0));  // not S + i
}

TEST(CampaignDraw, DispersedStaysWithinTheSpreadAndTheBox) {
  CampaignOptions o;
  const Profile ref = reference_profile();
  double max_da = 0, max_ds = 0;
  for (std::int64_t i = 0; i < 2000; ++i) {
    const Profile p = draw_trajectory(o, i).profile;
    check_profile(p);
    for (std::size_t k = 0; k < 6; ++k) {
      max_da = std::max(max_da, std::fabs(p.alpha_deg[k] - ref.alpha_deg[k]));
      max_ds = std::max(max_ds, std::fabs(p.sigma_deg[k] - ref.sigma_deg[k]));
    }
  }
  EXPECT_LE(max_da, 2.0);
  EXPECT_GT(max_da, 1.9);  // the whole spread is used
  EXPECT_LE(max_ds, 10.0);
  EXPECT_GT(max_ds, 9.9);
  // Nodes at the bound (alpha 40 deg) are clipped, not moved outside.
  int at_bound = 0;
  for (std::int64_t i = 0; i < 200; ++i) at_bound += draw_trajectory(o, i).profile.alpha_deg[1] == 40.0;
  EXPECT_GT(at_bound, 60);  // about half
  EXPECT_LT(at_bound, 140);
}

TEST(CampaignDraw, UniformCoversTheBoxWithTheRightMean) {
  CampaignOptions o;
  o.controls = ControlDraw::uniform;
  double sum_a = 0, sum_s = 0, min_s = 90, max_s = 0;
  const int n = 4000;
  for (std::int64_t i = 0; i < n; ++i) {
    const Profile p = draw_trajectory(o, i).profile;
    sum_a += p.alpha_deg[2];
    sum_s += p.sigma_deg[4];
    min_s = std::min(min_s, p.sigma_deg[4]);
    max_s = std::max(max_s, p.sigma_deg[4]);
  }
  // Mean of U(15, 40) = 27.5 (sd 7.2 / sqrt(4000) = 0.11), of U(0, 90) = 45 (sd 0.41).
  EXPECT_NEAR(sum_a / n, 27.5, 0.5);
  EXPECT_NEAR(sum_s / n, 45.0, 1.7);
  EXPECT_LT(min_s, 0.5);
  EXPECT_GT(max_s, 89.5);
}

TEST(CampaignDraw, WindSeedsOnlyWithWindAndBelow2To53) {
  CampaignOptions o;
  EXPECT_FALSE(draw_trajectory(o, 5).wind_seed);
  o.wind = true;
  std::set<std::uint64_t> seeds;
  for (std::int64_t i = 0; i < 100; ++i) {
    const auto s = draw_trajectory(o, i).wind_seed;
    ASSERT_TRUE(s);
    EXPECT_LT(*s, std::uint64_t{1} << 53);
    seeds.insert(*s);
  }
  EXPECT_EQ(seeds.size(), 100u);
  // The controls do not change with the wind (the same trajectories per wind case).
  CampaignOptions no = o;
  no.wind = false;
  EXPECT_EQ(draw_trajectory(o, 3).profile.sigma_deg, draw_trajectory(no, 3).profile.sigma_deg);
}

CampaignRow sample_row(std::int64_t index) {
  CampaignRow r;
  r.index = index;
  r.alpha_deg = {15.0, 40.0, 0.1, 1.0 / 3.0, 39.999999999999993, 20.1549};
  r.sigma_deg = {0.0, 90.0, 5e-324, 7.2243, 1e-300, 63.1416};
  r.wind_seed = index % 2 ? 9007199254740991 : -1;
  r.outcome = "taem";
  r.status = "stopped";
  r.t = 1190.0123456789012;
  r.H = 27500.000000000004;
  r.mach = 2.65;
  r.d_deg = -0.0;
  r.state = {6.4e6, 0.1, -0.2, 800.5, -0.01, 1.5, 3.728e8};
  r.q_c_max = 519400.5;
  r.n_g_max = std::numeric_limits<double>::infinity();
  r.q_bar_max = std::nan("");
  r.violations = 2;
  r.steps = 1234567;
  r.gstops = 41;
  r.cpu_us = 712.25;
  return r;
}

TEST(CampaignCsv, RowsRoundTripBitForBit) {
  const CampaignRow a = sample_row(3);
  const std::string line = format_campaign_row(a);
  ASSERT_EQ(line.back(), '\n');
  CampaignRow b;
  ASSERT_TRUE(parse_campaign_row(line.substr(0, line.size() - 1), b)) << line;
  EXPECT_EQ(b.index, a.index);
  EXPECT_EQ(b.alpha_deg, a.alpha_deg);
  EXPECT_EQ(b.sigma_deg, a.sigma_deg);
  EXPECT_EQ(b.wind_seed, a.wind_seed);
  EXPECT_EQ(b.t, a.t);
  EXPECT_EQ(b.H, a.H);
  EXPECT_EQ(b.state, a.state);
  EXPECT_TRUE(std::signbit(b.d_deg));
  EXPECT_TRUE(std::isinf(b.n_g_max));
  EXPECT_TRUE(std::isnan(b.q_bar_max));
  EXPECT_EQ(b.steps, a.steps);
  EXPECT_EQ(format_campaign_row(b), line);
  // The header names the columns of the row.
  int commas_h = 0, commas_r = 0;
  for (char c : campaign_csv_header()) commas_h += c == ',';
  for (char c : line) commas_r += c == ',';
  EXPECT_EQ(commas_h, commas_r);
  EXPECT_EQ(campaign_csv_header().rfind("index,alpha1", 0), 0u);
}

TEST(CampaignCsv, StatusTextCannotBreakTheRow) {
  CampaignRow a = sample_row(1);
  a.outcome = "error";
  a.status = "bad, very bad\nsecond line";
  const std::string line = format_campaign_row(a);
  EXPECT_EQ(testing::count_lines(line), 1);
  CampaignRow b;
  ASSERT_TRUE(parse_campaign_row(line.substr(0, line.size() - 1), b));
  EXPECT_EQ(b.status, "bad; very bad second line");
}

TEST(CampaignCsv, ATornLastLineIsDroppedAndReported) {
  const std::string path = temp_path("torn.csv");
  const std::string r0 = format_campaign_row(sample_row(0)), r1 = format_campaign_row(sample_row(1));
  {
    std::ofstream out(path, std::ios::binary);
    out << campaign_csv_header() << r0 << r1.substr(0, r1.size() / 2);
  }
  CampaignFile f = read_campaign_csv(path);
  ASSERT_EQ(f.rows.size(), 1u);
  EXPECT_TRUE(f.torn_tail);
  EXPECT_EQ(f.valid_bytes, campaign_csv_header().size() + r0.size());
  {  // a complete last line without its newline is torn too (the write stopped before it)
    std::ofstream out(path, std::ios::binary);
    out << campaign_csv_header() << r0 << r1.substr(0, r1.size() - 1);
  }
  f = read_campaign_csv(path);
  EXPECT_EQ(f.rows.size(), 1u);
  EXPECT_TRUE(f.torn_tail);
  {  // garbage before the last line is not a campaign file
    std::ofstream out(path, std::ios::binary);
    out << campaign_csv_header() << "1,2,3\n" << r0;
  }
  EXPECT_THROW(read_campaign_csv(path), std::runtime_error);
  {
    std::ofstream out(path, std::ios::binary);
    out << "t,H\n1,2\n";
  }
  EXPECT_THROW(read_campaign_csv(path), std::runtime_error);
}

TEST(CampaignWriter, WritesChunksInIndexOrderWhateverTheyArriveIn) {
  const std::string path = temp_path("ordered.csv");
  {
    OrderedRowWriter w(path, 0, false, 0);
    w.put(4, {sample_row(4), sample_row(5)});
    w.put(2, {sample_row(2), sample_row(3)});
    EXPECT_EQ(w.next_index(), 0);
    EXPECT_EQ(read_text(path), campaign_csv_header());  // nothing before row 0
    w.put(0, {sample_row(0), sample_row(1)});
    EXPECT_EQ(w.next_index(), 6);
    w.put(8, {sample_row(8)});
    EXPECT_EQ(w.finish(), 1);  // row 8 waits for 6-7: not written
  }
  const CampaignFile f = read_campaign_csv(path);
  ASSERT_EQ(f.rows.size(), 6u);
  for (std::size_t i = 0; i < 6; ++i) EXPECT_EQ(f.rows[i].index, static_cast<std::int64_t>(i));
  EXPECT_FALSE(f.torn_tail);
}

TEST(CampaignWriter, AnUnwritablePathIsAnError) {
  EXPECT_THROW(OrderedRowWriter("/nonexistent-dir/x.csv", 0, false, 0), std::runtime_error);
}

TEST(CampaignRunner, ChunksCoverTheRangeOnceInOrder) {
  ChunkQueue q(3, 20, 4);
  std::vector<Chunk> got;
  while (auto c = q.next()) got.push_back(*c);
  ASSERT_EQ(got.size(), 5u);  // 3-6, 7-10, 11-14, 15-18, 19
  EXPECT_EQ(got.front().first, 3);
  EXPECT_EQ(got.back().first, 19);
  EXPECT_EQ(got.back().count, 1);
  for (std::size_t i = 1; i < got.size(); ++i) EXPECT_EQ(got[i].first, got[i - 1].first + got[i - 1].count);
  ChunkQueue s(0, 10, 2);
  s.stop();
  EXPECT_FALSE(s.next());
  EXPECT_GE(default_chunk_size(5000, 2), 1);
  EXPECT_LE(default_chunk_size(5000000, 2), 64);
  // Batch mode: at least 16 batches per chunk (few idle lanes in its last rounds).
  EXPECT_EQ(default_chunk_size(400, 1, 8), 128);
  EXPECT_EQ(default_chunk_size(5000000, 2, 4), 64);
  EXPECT_EQ(default_chunk_size(400, 1, 1), 25);
}

TEST(CampaignSummary, StatisticsOfKnownSamples) {
  std::vector<double> v;
  for (int i = 1; i <= 101; ++i) v.push_back(i);
  v.push_back(std::nan(""));  // not counted
  const Statistics s = statistics(v);
  EXPECT_EQ(s.count, 101);
  EXPECT_DOUBLE_EQ(s.mean, 51.0);
  EXPECT_DOUBLE_EQ(s.p5, 6.0);
  EXPECT_DOUBLE_EQ(s.p50, 51.0);
  EXPECT_DOUBLE_EQ(s.p95, 96.0);
  EXPECT_DOUBLE_EQ(s.min, 1.0);
  EXPECT_DOUBLE_EQ(s.max, 101.0);
  // Sample standard deviation of 1..101: sqrt(101 * 102 / 12).
  EXPECT_NEAR(s.std, std::sqrt(101.0 * 102.0 / 12.0), 1e-12);
  EXPECT_DOUBLE_EQ(quantile_sorted({0.0, 10.0}, 0.25), 2.5);
}

TEST(CampaignSummary, CountsAgreeWithTheRows) {
  std::vector<CampaignRow> rows;
  for (int i = 0; i < 5; ++i) rows.push_back(sample_row(i));
  rows[1].outcome = "low_mach";
  rows[2].outcome = "t_max";
  rows[2].status = "success";
  rows[3].q_c_max = 6e5;  // above 530 kW/m^2
  const auto j = campaign_summary(CampaignOptions{}, rows, RunInfo{});
  EXPECT_EQ(j["rows"], 5);
  EXPECT_EQ(j["outcomes"]["taem"], 3);
  EXPECT_EQ(j["outcomes"]["low_mach"], 1);
  EXPECT_EQ(j["terminal"], 4);
  EXPECT_EQ(j["failed"], 1);
  EXPECT_EQ(j["violations"]["q_c"], 1);
  EXPECT_EQ(j["violations"]["n_g"], 5);  // inf > 2.5
  EXPECT_EQ(j["quantities"]["t"]["count"], 4);
  EXPECT_DOUBLE_EQ(j["cpu_s"].get<double>(), 5 * 712.25e-6);
}

TEST(Progress, LineShowsCountPercentRateAndEta) {
  const std::string s = ProgressBar::format("mc", 50, 200, 2.0);
  EXPECT_NE(s.find("50/200"), std::string::npos) << s;
  EXPECT_NE(s.find("25.0%"), std::string::npos) << s;
  EXPECT_NE(s.find("25/s"), std::string::npos) << s;
  EXPECT_NE(s.find("ETA 6.0 s"), std::string::npos) << s;
  EXPECT_NE(s.find("[######------------------]"), std::string::npos) << s;
  EXPECT_THROW(parse_progress_mode("maybe"), std::invalid_argument);
}

}  // namespace
}  // namespace taylorc::reentry

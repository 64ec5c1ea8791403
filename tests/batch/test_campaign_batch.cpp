// reentry montecarlo --batch: HORUS campaigns flown in the lanes of a batch
// kernel give the scalar campaign's CSV rows, every column but cpu_us, with
// uniform controls (every lane its own alpha/sigma profile) and with and
// without wind (every lane its own wind tables and G-stops).
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "apps/reentry/campaign.hpp"
#include "apps/reentry/campaign_batch_width.hpp"
#include "apps/reentry/campaign_csv.hpp"
#include "compiler/backend/llvm/batch_jit.hpp"
#include "runtime/integrator/step_control.hpp"

namespace taylorc::reentry {
namespace {

// The row as CSV without its last column (cpu_us).
std::string without_cpu(const CampaignRow& row) {
  std::string line = format_campaign_row(row);
  return line.substr(0, line.rfind(','));
}

// shape: the JIT's (auto: the unrolled batch shape at W <= the host's
// width); "compact" keeps a test's cold compiles cheap.
void check_campaign(bool wind, double tol, int width, const char* shape = "auto") {
  SCOPED_TRACE(std::string(wind ? "wind" : "no wind") + " tol " + std::to_string(tol) + " W " + std::to_string(width));
  CampaignOptions o;
  o.n = 7;  // not a multiple of the width: refill and a ragged last round
  o.seed = 11;
  o.wind = wind;
  o.controls = ControlDraw::uniform;
  o.tol = tol;
  o.jit_shape = shape;
  o.batch = 1;
  const Campaign scalar(o);
  ASSERT_EQ(scalar.batch_width(), 1);
  o.batch = width;
  const Campaign batch(o);
  ASSERT_EQ(batch.batch_width(), width);
  const std::vector<CampaignRow> got = batch.fly_rows(0, o.n);
  ASSERT_EQ(got.size(), static_cast<std::size_t>(o.n));
  std::vector<std::string> outcomes;
  for (std::int64_t i = 0; i < o.n; ++i) {
    const CampaignRow want = scalar.fly(i);
    EXPECT_EQ(without_cpu(got[static_cast<std::size_t>(i)]), without_cpu(want)) << "row " << i;
    EXPECT_GT(want.steps, 50);
    outcomes.push_back(want.outcome);
  }
  // Not vacuous: the uniform controls end the flights differently.
  std::sort(outcomes.begin(), outcomes.end());
  EXPECT_GT(std::unique(outcomes.begin(), outcomes.end()) - outcomes.begin(), 1);
}

TEST(CampaignBatch, HorusLanesGiveTheScalarRows) { check_campaign(false, 1e-8, 4); }
TEST(CampaignBatch, HorusWindLanesGiveTheScalarRows) { check_campaign(true, 1e-8, 8); }
TEST(CampaignBatch, HorusWindTightToleranceTwoLanes) { check_campaign(true, 1e-12, 2, "compact"); }

// --batch auto (campaign_batch_width.hpp): the widest native width, but 1
// where a cold batch kernel would cost more than it saves.
TEST(CampaignBatch, AutoChoosesTheWidthByCacheAndCampaignSize) {
  BatchWidthQuery q;
  q.batchable = true;
  q.compiles = true;
  q.host_width = 4;
  q.trajectories = 100;
  EXPECT_EQ(choose_batch_width(q), 1);  // cold and small: the compilation would not pay
  q.trajectories = kBatchCompilePaysFrom;
  EXPECT_EQ(choose_batch_width(q), 4);  // cold but long enough
  q.trajectories = 1;
  q.cached = true;
  EXPECT_EQ(choose_batch_width(q), 4);  // cached: milliseconds
  q.cached = false;
  q.compiles = false;
  EXPECT_EQ(choose_batch_width(q), 4);  // the interpreter compiles nothing
  q.host_width = 8;
  EXPECT_EQ(choose_batch_width(q), 8);
  q.batchable = false;
  EXPECT_EQ(choose_batch_width(q), 1);  // rkf56, odeint, the cpp backend
  q.requested = 2;
  EXPECT_EQ(choose_batch_width(q), 2);  // an explicit width is taken as given
}

TEST(CampaignBatch, AutoIsTheHostsWidthForTsiOnACachedOrInterpretedKernelElseOne) {
  CampaignOptions o;
  o.n = 1;
  KernelRequest req;
  req.order = automatic_order(o.tol);
  load_horus_batch_kernel(req, host_batch_width());  // now in the memory cache
  EXPECT_EQ(Campaign(o).batch_width(), host_batch_width());
  o.backend = Backend::interp;
  EXPECT_EQ(Campaign(o).batch_width(), host_batch_width());
  o.backend = Backend::jit;
  o.integrator = Integrator::rkf56;
  EXPECT_EQ(Campaign(o).batch_width(), 1);
  o.batch = 4;
  EXPECT_THROW(check_campaign_options(o), std::invalid_argument);
  o.integrator = Integrator::tsi;
  o.batch = 3;
  EXPECT_THROW(check_campaign_options(o), std::invalid_argument);
  o.batch = 4;
  o.backend = Backend::cpp;
  EXPECT_THROW(check_campaign_options(o), std::invalid_argument);
}

}  // namespace
}  // namespace taylorc::reentry

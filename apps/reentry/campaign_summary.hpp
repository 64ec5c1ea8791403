// The campaign's summary (reentry montecarlo --summary): counts by outcome
// and status, per final quantity mean / std / min / max and the 5, 50, 95 %
// percentiles (linear interpolation between order statistics, finite
// values only), constraint violations, CPU and wall time.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "apps/reentry/campaign.hpp"

namespace taylorc::reentry {

struct Statistics {
  std::int64_t count = 0;  // finite values
  double mean = 0, std = 0, min = 0, max = 0, p5 = 0, p50 = 0, p95 = 0;
};
Statistics statistics(std::vector<double> values);
// The q-quantile (0..1) of sorted values (linear interpolation).
double quantile_sorted(const std::vector<double>& sorted, double q);

struct RunInfo {
  double wall_s = 0;
  int threads = 1;        // per rank
  int threads_total = 0;  // over all ranks (0: threads)
  int ranks = 1;
  int batch = 1;  // trajectories per kernel call (--batch auto's choice)
  bool interrupted = false;
  std::int64_t resumed_rows = 0;  // rows read back from the file (--resume)
};

// Keys: n, rows, seed, options {...}, outcomes {outcome: count}, statuses,
// terminal, failed, quantities {t, H, mach, d_deg, V, gamma_deg, chi_deg,
// Q, q_c_max, n_g_max, q_bar_max, steps, gstops, cpu_us: statistics},
// violations {trajectories, q_c, n_g, q_bar}, cpu_s, wall_s,
// trajectories_per_s, threads, ranks, batch, interrupted.
nlohmann::ordered_json campaign_summary(const CampaignOptions& o, const std::vector<CampaignRow>& rows,
                                        const RunInfo& run);

// The campaign's options as JSON (also the manifest's).
nlohmann::ordered_json campaign_options_json(const CampaignOptions& o);

// "5000 trajectories in 3.21 s (2 threads, 1557/s, CPU 6.2 s): taem 4870, low_mach 130"
std::string campaign_one_line(const std::vector<CampaignRow>& rows, const RunInfo& run);

}  // namespace taylorc::reentry

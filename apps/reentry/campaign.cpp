#include "apps/reentry/campaign.hpp"

#include <time.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "apps/reentry/campaign_batch_width.hpp"
#include "apps/reentry/option_checks.hpp"
#include "compiler/backend/llvm/batch_jit.hpp"
#include "runtime/integrator/step_control.hpp"

namespace taylorc::reentry {

namespace {

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

double clip(double v, double lo, double hi) { return std::min(hi, std::max(lo, v)); }

}  // namespace

ControlDraw parse_control_draw(const std::string& name) {
  if (name == "dispersed") return ControlDraw::dispersed;
  if (name == "uniform") return ControlDraw::uniform;
  throw std::invalid_argument("--controls: '" + name + "' (dispersed or uniform)");
}

const char* to_string(ControlDraw c) { return c == ControlDraw::dispersed ? "dispersed" : "uniform"; }

void check_campaign_options(const CampaignOptions& o) {
  require_at_least("--n", static_cast<double>(o.n), 1.0);
  require_at_least("--alpha-spread", o.alpha_spread_deg, 0.0);
  require_at_least("--sigma-spread", o.sigma_spread_deg, 0.0);
  require_positive("--tol", o.tol);
  require_positive("--t-max", o.t_max);
  require_at_least("--order", o.order, 0.0);
  if (o.order != 0 && o.integrator != Integrator::tsi)
    throw std::invalid_argument("--order is the Taylor order (tsi only)");
  if (o.wind && o.cartesian) throw std::invalid_argument("--cartesian flies the model without wind");
  if (o.batch != 0 && o.batch != 1 && o.batch != 2 && o.batch != 4 && o.batch != 8)
    throw std::invalid_argument("--batch: " + std::to_string(o.batch) + " (auto, 1, 2, 4 or 8)");
  if (o.batch > 1 && (o.integrator != Integrator::tsi || o.backend == Backend::cpp))
    throw std::invalid_argument("--batch " + std::to_string(o.batch) +
                                " needs --integrator tsi and --backend jit (or interp)");
  if (o.backend == Backend::interp && o.n > 1000)
    throw std::invalid_argument("--backend interp is the slow reference; use cpp or jit for campaigns");
}

std::uint64_t stream_seed(std::uint64_t seed, std::int64_t index) {
  return splitmix64(splitmix64(seed) + static_cast<std::uint64_t>(index));
}

TrajectoryDraw draw_trajectory(const CampaignOptions& o, std::int64_t index) {
  PortableNormal rng(stream_seed(o.seed, index));
  const Profile ref = reference_profile();
  TrajectoryDraw d;
  // One node: uniform over [lo, hi], or the reference node +- spread, clipped.
  const auto node = [&](double reference, double spread, double lo, double hi) {
    const double u = rng.uniform();
    return o.controls == ControlDraw::uniform ? lo + u * (hi - lo) : clip(reference + (2.0 * u - 1.0) * spread, lo, hi);
  };
  for (std::size_t k = 0; k < 6; ++k)
    d.profile.alpha_deg[k] = node(ref.alpha_deg[k], o.alpha_spread_deg, kAlphaMinDeg, kAlphaMaxDeg);
  for (std::size_t k = 0; k < 6; ++k)
    d.profile.sigma_deg[k] = node(ref.sigma_deg[k], o.sigma_spread_deg, kSigmaMinDeg, kSigmaMaxDeg);
  // uniform() is (k + 1/2) 2^-53 with k 53 random bits: k is exact.
  if (o.wind) d.wind_seed = static_cast<std::uint64_t>(std::floor(rng.uniform() * 0x1.0p53));
  return d;
}

bool CampaignRow::terminal() const { return status == "stopped"; }

double thread_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

Campaign::Campaign(const CampaignOptions& o) : o_(o) {
  check_campaign_options(o_);
  KernelRequest req;
  req.backend = o_.backend;
  req.wind = o_.wind;
  req.cartesian = o_.cartesian;
  // As `reentry simulate` asks for it (the JIT's shape choice).
  req.order = o_.order > 0 ? o_.order : automatic_order(o_.tol);
  req.models_dir = o_.models_dir;
  req.jit_shape = o_.jit_shape;
  sim_ = std::make_unique<Simulator>(load_horus_kernel(req).kernel);
  BatchWidthQuery q;  // --batch auto: campaign_batch_width.hpp
  q.requested = o_.batch;
  q.batchable = o_.integrator == Integrator::tsi && o_.backend != Backend::cpp;
  q.compiles = o_.backend == Backend::jit;
  q.host_width = host_batch_width();
  q.trajectories = o_.n;
  q.cached = q.requested == 0 && q.batchable && q.compiles && horus_batch_kernel_cached(req, q.host_width);
  batch_width_ = choose_batch_width(q);
  if (batch_width_ > 1) batch_ = load_horus_batch_kernel(req, batch_width_);
  if (o_.wind) {
    const std::string dir = o_.models_dir.empty() ? default_models_dir() : o_.models_dir;
    wind_stats_ =
        std::make_shared<const WindStatistics>(read_wind_statistics(dir + "/data/wind_statistics_summary.csv"));
  }
}

std::string Campaign::model() const { return o_.wind ? "horus_wind" : o_.cartesian ? "horus_cartesian" : "horus"; }

FlightSpec Campaign::spec(std::int64_t index) const { return spec(draw_trajectory(o_, index)); }

FlightSpec Campaign::spec(const TrajectoryDraw& d) const {
  FlightSpec spec;
  spec.profile = d.profile;
  spec.integrator = o_.integrator;
  spec.tol = o_.tol;
  spec.order = o_.order;
  spec.t_max = o_.t_max;
  spec.log_gstops = false;  // a row has the counts only
  if (d.wind_seed) spec.wind = generate_wind(*wind_stats_, *d.wind_seed).smoothed;
  return spec;
}

CampaignRow make_row(std::int64_t index, const FlightSpec& spec, std::optional<std::uint64_t> wind_seed,
                     const FlightResult& r) {
  CampaignRow row;
  row.index = index;
  row.alpha_deg = spec.profile.alpha_deg;
  row.sigma_deg = spec.profile.sigma_deg;
  row.wind_seed = wind_seed ? static_cast<std::int64_t>(*wind_seed) : -1;
  row.outcome = r.outcome;
  row.status = r.status;
  row.t = r.t;
  row.H = r.H;
  row.mach = r.mach;
  row.d_deg = r.d / kDeg;
  row.state = r.state;
  row.q_c_max = r.q_c.value;
  row.n_g_max = r.n_g.value;
  row.q_bar_max = r.q_bar.value;
  row.violations = static_cast<std::int64_t>(r.violations.size());
  row.steps = r.steps;
  row.gstops = r.gstops_piecewise + r.gstops_table;
  return row;
}

CampaignRow Campaign::fly(std::int64_t index) const {
  const TrajectoryDraw d = draw_trajectory(o_, index);
  const double c0 = thread_cpu_seconds();
  CampaignRow row;
  try {
    const FlightSpec s = spec(d);
    const double c1 = thread_cpu_seconds();
    const FlightResult r = sim_->fly(s);
    row = make_row(index, s, d.wind_seed, r);
    row.cpu_us = 1e6 * (thread_cpu_seconds() - c1);
  } catch (const std::exception& e) {
    // A flight that throws is a row too: the campaign goes on.
    row.index = index;
    row.alpha_deg = d.profile.alpha_deg;
    row.sigma_deg = d.profile.sigma_deg;
    row.wind_seed = d.wind_seed ? static_cast<std::int64_t>(*d.wind_seed) : -1;
    row.outcome = "error";
    row.status = e.what();
    row.cpu_us = 1e6 * (thread_cpu_seconds() - c0);
  }
  return row;
}

std::vector<CampaignRow> Campaign::fly_rows(std::int64_t first, std::int64_t count) const {
  if (batch_width_ > 1) return fly_batch(first, count);
  std::vector<CampaignRow> rows;
  rows.reserve(static_cast<std::size_t>(count));
  for (std::int64_t i = first; i < first + count; ++i) rows.push_back(fly(i));
  return rows;
}

}  // namespace taylorc::reentry

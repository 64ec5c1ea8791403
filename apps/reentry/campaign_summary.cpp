#include "apps/reentry/campaign_summary.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

namespace taylorc::reentry {

double quantile_sorted(const std::vector<double>& s, double q) {
  if (s.empty()) return std::nan("");
  const double pos = q * static_cast<double>(s.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, s.size() - 1);
  return s[lo] + (pos - static_cast<double>(lo)) * (s[hi] - s[lo]);
}

Statistics statistics(std::vector<double> values) {
  values.erase(std::remove_if(values.begin(), values.end(), [](double v) { return !std::isfinite(v); }), values.end());
  Statistics st;
  st.count = static_cast<std::int64_t>(values.size());
  if (values.empty()) {
    st.mean = st.std = st.min = st.max = st.p5 = st.p50 = st.p95 = std::nan("");
    return st;
  }
  std::sort(values.begin(), values.end());
  double sum = 0;
  for (double v : values) sum += v;
  st.mean = sum / static_cast<double>(values.size());
  double ss = 0;
  for (double v : values) ss += (v - st.mean) * (v - st.mean);
  st.std = values.size() > 1 ? std::sqrt(ss / static_cast<double>(values.size() - 1)) : 0.0;
  st.min = values.front();
  st.max = values.back();
  st.p5 = quantile_sorted(values, 0.05);
  st.p50 = quantile_sorted(values, 0.50);
  st.p95 = quantile_sorted(values, 0.95);
  return st;
}

nlohmann::ordered_json campaign_options_json(const CampaignOptions& o) {
  nlohmann::ordered_json j;
  j["n"] = o.n;
  j["seed"] = o.seed;
  j["wind"] = o.wind;
  j["controls"] = to_string(o.controls);
  j["alpha_spread_deg"] = o.alpha_spread_deg;
  j["sigma_spread_deg"] = o.sigma_spread_deg;
  j["tol"] = o.tol;
  j["order"] = o.order;
  j["integrator"] = to_string(o.integrator);
  j["backend"] = to_string(o.backend);
  j["cartesian"] = o.cartesian;
  j["t_max"] = o.t_max;
  return j;
}

nlohmann::ordered_json campaign_summary(const CampaignOptions& o, const std::vector<CampaignRow>& rows,
                                        const RunInfo& run) {
  nlohmann::ordered_json j;
  j["n"] = o.n;
  j["rows"] = rows.size();
  j["seed"] = o.seed;
  j["options"] = campaign_options_json(o);
  std::map<std::string, std::int64_t> outcomes, statuses;
  std::int64_t terminal = 0;
  for (const CampaignRow& r : rows) {
    ++outcomes[r.outcome];
    ++statuses[r.status];
    terminal += r.terminal();
  }
  j["outcomes"] = outcomes;
  j["statuses"] = statuses;
  j["terminal"] = terminal;
  j["failed"] = static_cast<std::int64_t>(rows.size()) - terminal;

  struct Quantity {
    const char* name;
    double (*get)(const CampaignRow&);
  };
  static const Quantity quantities[] = {
      {"t", [](const CampaignRow& r) { return r.t; }},
      {"H", [](const CampaignRow& r) { return r.H; }},
      {"mach", [](const CampaignRow& r) { return r.mach; }},
      {"d_deg", [](const CampaignRow& r) { return r.d_deg; }},
      {"V", [](const CampaignRow& r) { return r.state[3]; }},
      {"gamma_deg", [](const CampaignRow& r) { return r.state[4] / kDeg; }},
      {"chi_deg", [](const CampaignRow& r) { return r.state[5] / kDeg; }},
      {"Q", [](const CampaignRow& r) { return r.state[6]; }},
      {"q_c_max", [](const CampaignRow& r) { return r.q_c_max; }},
      {"n_g_max", [](const CampaignRow& r) { return r.n_g_max; }},
      {"q_bar_max", [](const CampaignRow& r) { return r.q_bar_max; }},
      {"steps", [](const CampaignRow& r) { return static_cast<double>(r.steps); }},
      {"gstops", [](const CampaignRow& r) { return static_cast<double>(r.gstops); }},
      {"cpu_us", [](const CampaignRow& r) { return r.cpu_us; }},
  };
  nlohmann::ordered_json q;
  for (const Quantity& qu : quantities) {
    std::vector<double> v;
    v.reserve(rows.size());
    // Final quantities over the flights that ended on a model event.
    for (const CampaignRow& r : rows)
      if (r.terminal() || std::string(qu.name) == "cpu_us") v.push_back(qu.get(r));
    const Statistics s = statistics(std::move(v));
    q[qu.name] = {{"count", s.count}, {"mean", s.mean}, {"std", s.std}, {"min", s.min},
                  {"max", s.max},     {"p5", s.p5},     {"p50", s.p50}, {"p95", s.p95}};
  }
  j["quantities"] = q;

  std::int64_t any = 0, qc = 0, ng = 0, qbar = 0;
  double cpu_us = 0;
  for (const CampaignRow& r : rows) {
    any += r.violations > 0;
    qc += r.q_c_max > kHeatFluxLimit;
    ng += r.n_g_max > kLoadLimit;
    qbar += r.q_bar_max > kDynPressureLimit;
    cpu_us += r.cpu_us;
  }
  j["violations"] = {{"trajectories", any}, {"q_c", qc}, {"n_g", ng}, {"q_bar", qbar}};
  j["limits"] = {{"q_c", kHeatFluxLimit}, {"n_g", kLoadLimit}, {"q_bar", kDynPressureLimit}};
  j["cpu_s"] = cpu_us * 1e-6;
  j["wall_s"] = run.wall_s;
  const auto flown = static_cast<double>(rows.size()) - static_cast<double>(run.resumed_rows);
  j["trajectories_per_s"] = run.wall_s > 0 ? flown / run.wall_s : 0.0;
  j["threads"] = run.threads;
  j["threads_total"] = run.threads_total > 0 ? run.threads_total : run.threads;
  j["ranks"] = run.ranks;
  j["batch"] = run.batch;
  j["resumed_rows"] = run.resumed_rows;
  j["interrupted"] = run.interrupted;
  return j;
}

std::string campaign_one_line(const std::vector<CampaignRow>& rows, const RunInfo& run) {
  std::map<std::string, std::int64_t> outcomes;
  double cpu_us = 0;
  for (const CampaignRow& r : rows) {
    ++outcomes[r.outcome];
    cpu_us += r.cpu_us;
  }
  const double flown = static_cast<double>(rows.size() - static_cast<std::size_t>(run.resumed_rows));
  char buf[256];
  std::snprintf(buf, sizeof buf, "%zu trajectories%s in %.2f s (%d thread%s%s%s, %.0f/s, CPU %.2f s):", rows.size(),
                run.interrupted ? " (interrupted)" : "", run.wall_s, run.threads, run.threads == 1 ? "" : "s",
                run.ranks > 1 ? (", " + std::to_string(run.ranks) + " ranks").c_str() : "",
                run.batch > 1 ? (", batch " + std::to_string(run.batch)).c_str() : "",
                run.wall_s > 0 ? flown / run.wall_s : 0.0, cpu_us * 1e-6);
  std::ostringstream o;
  o << buf;
  bool first = true;
  for (const auto& [name, count] : outcomes) {
    o << (first ? " " : ", ") << name << " " << count;
    first = false;
  }
  return o.str();
}

}  // namespace taylorc::reentry

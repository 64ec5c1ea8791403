#include "apps/reentry/report.hpp"

#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace taylorc::reentry {

namespace {

nlohmann::ordered_json array6(const std::array<double, 6>& a) {
  nlohmann::ordered_json j = nlohmann::ordered_json::array();
  for (double v : a) j.push_back(v);
  return j;
}

}  // namespace

std::string format_number(const char* format, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

nlohmann::ordered_json json_report(const FlightResult& r, const RunContext& ctx) {
  nlohmann::ordered_json j;
  j["model"] = ctx.model;
  j["backend"] = ctx.backend;
  j["integrator"] = ctx.integrator;
  j["tol"] = ctx.tol;
  j["order"] = r.order;
  if (ctx.wind_seed) j["wind"] = {{"source", "seed"}, {"seed", *ctx.wind_seed}};
  else if (!ctx.wind_file.empty()) j["wind"] = {{"source", "file"}, {"file", ctx.wind_file}};
  else j["wind"] = nullptr;
  j["outcome"] = r.outcome;
  j["status"] = r.status;
  j["t"] = r.t;
  const char* names[7] = {"r", "tau", "delta", "V", "gamma", "chi", "Q"};
  nlohmann::ordered_json state;
  for (int i = 0; i < 7; ++i) state[names[i]] = r.state[static_cast<std::size_t>(i)];
  j["state"] = state;
  j["H"] = r.H;
  j["mach"] = r.mach;
  j["d"] = r.d;
  j["d_deg"] = r.d / kDeg;
  j["E_nodes"] = array6(ctx.energy_nodes);
  j["alpha_nodes_deg"] = array6(ctx.profile.alpha_deg);
  j["sigma_nodes_deg"] = array6(ctx.profile.sigma_deg);
  j["bank_sign0"] = r.bank_sign0;
  j["bank_reversals"] = r.reversals;
  j["max"] = {{"q_c", {r.q_c.value, r.q_c.t}}, {"n_g", {r.n_g.value, r.n_g.t}}, {"q_bar", {r.q_bar.value, r.q_bar.t}}};
  j["max_method"] = describe(r.max_method);
  j["limits"] = {{"q_c", kHeatFluxLimit}, {"n_g", kLoadLimit}, {"q_bar", kDynPressureLimit}};
  nlohmann::ordered_json viol = nlohmann::ordered_json::array();
  for (const auto& v : r.violations)
    viol.push_back({{"constraint", v.constraint}, {"t_start", v.t_start}, {"t_end", v.t_end}});
  j["violations"] = viol;
  j["steps"] = r.steps;
  if (ctx.integrator != "tsi") {
    j["rejected_steps"] = r.rejected_steps;
    j["rhs_calls"] = r.rhs_calls;
  }
  j["gstops"] = {{"piecewise", r.gstops_piecewise}, {"table", r.gstops_table}};
  nlohmann::ordered_json ev = nlohmann::ordered_json::array();
  for (const auto& e : r.events)
    ev.push_back({{"name", e.name}, {"t", e.t}, {"direction", e.crossing > 0 ? "up" : e.crossing < 0 ? "down" : "-"}});
  j["events"] = ev;
  return j;
}

std::string text_summary(const FlightResult& r, const RunContext& ctx) {
  std::ostringstream o;
  o << "reentry: " << ctx.model;
  if (ctx.wind_seed) o << " (wind seed " << *ctx.wind_seed << ")";
  else if (!ctx.wind_file.empty()) o << " (wind file " << ctx.wind_file << ")";
  else o << " (no wind)";
  o << ", backend " << ctx.backend << ", integrator " << ctx.integrator << ", tol " << format_number("%g", ctx.tol)
    << ", order " << r.order << "\n";
  o << "outcome: " << r.outcome << " at t = " << format_number("%.3f", r.t)
    << " s: H = " << format_number("%.3f", r.H / 1000.0) << " km, Mach " << format_number("%.4f", r.mach)
    << ", d = " << format_number("%.4f", r.d / kDeg) << " deg\n";
  o << "  final V = " << format_number("%.3f", r.state[3])
    << " m/s, gamma = " << format_number("%.4f", r.state[4] / kDeg)
    << " deg, heat load Q = " << format_number("%.6g", r.state[6] / 1e6) << " MJ/m^2\n";
  o << "bank reversals: " << r.reversals.size() << " (initial sign " << (r.bank_sign0 > 0 ? "+1" : "-1") << ")";
  if (!r.reversals.empty()) {
    o << " at t =";
    for (std::size_t i = 0; i < r.reversals.size(); ++i) o << (i ? ", " : " ") << format_number("%.2f", r.reversals[i]);
    o << " s";
  }
  o << "\n";
  o << "maxima: q_c " << format_number("%.2f", r.q_c.value / 1e3) << " kW/m^2 (t = " << format_number("%.2f", r.q_c.t)
    << " s), n_g " << format_number("%.4f", r.n_g.value) << " g (t = " << format_number("%.2f", r.n_g.t)
    << " s), q_bar " << format_number("%.2f", r.q_bar.value) << " Pa (t = " << format_number("%.2f", r.q_bar.t)
    << " s)\n";
  o << "  limits 530 kW/m^2, 2.5 g, 10000 Pa\n";
  if (r.violations.empty()) {
    o << "violations: none\n";
  } else {
    o << "violations: " << r.violations.size() << "\n";
    for (const auto& v : r.violations)
      o << "  " << v.constraint << " from t = " << format_number("%.3f", v.t_start) << " to "
        << format_number("%.3f", v.t_end) << " s\n";
  }
  o << "steps " << r.steps;
  if (ctx.integrator != "tsi") o << " (" << r.rejected_steps << " rejected, " << r.rhs_calls << " RHS calls)";
  o << ", G-stops " << r.gstops_piecewise + r.gstops_table << " (piecewise " << r.gstops_piecewise << ", table "
    << r.gstops_table << "), model events " << r.events.size() << "\n";
  return o.str();
}

void write_trajectory_csv(const FlightResult& r, const std::string& path) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write '" + path + "'");
  out << "t,H,tau,delta,V,gamma,chi,Mach,alpha,sigma,q_c,n_g,q_bar,d,Q\n";
  char buf[512];
  for (const Sample& s : r.samples) {
    std::snprintf(buf, sizeof buf,
                  "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", s.t,
                  s.H, s.tau, s.delta, s.V, s.gamma, s.chi, s.Mach, s.alpha, s.sigma, s.q_c, s.n_g, s.q_bar, s.d, s.Q);
    out << buf;
  }
  if (!out) throw std::runtime_error("error writing '" + path + "'");
}

}  // namespace taylorc::reentry

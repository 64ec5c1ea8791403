#include "apps/reentry/compare.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace taylorc::reentry {

namespace {

// FlightResult and ReferenceResult name the end the same way.
template <class Result>
FinalValues end_values(const Result& r) {
  FinalValues f;
  f.outcome = r.outcome;
  f.t = r.t;
  f.v = {r.H, r.state[1], r.state[2], r.state[3], r.state[6]};
  return f;
}

}  // namespace

FinalValues final_values(const FlightResult& r) { return end_values(r); }
FinalValues final_values(const ReferenceResult& r) { return end_values(r); }

std::array<double, kCompared> relative_difference(const FinalValues& a, const FinalValues& b) {
  std::array<double, kCompared> d{};
  for (std::size_t i = 0; i < kCompared; ++i) d[i] = static_cast<double>((a.v[i] - b.v[i]) / b.v[i]);
  return d;
}

namespace {

FlightResult fly_with(const Simulator& sim, FlightSpec spec, Integrator integ) {
  spec.integrator = integ;
  FlightResult r = sim.fly(spec);
  if (!r.terminal)
    throw std::runtime_error(std::string(to_string(integ)) + " did not reach a terminal event (" + r.outcome + ")");
  return r;
}

CompareCase run_case(const Simulator& sim, const CompareSpec& spec, std::string name, std::optional<std::uint64_t> seed,
                     std::optional<WindSamples> wind) {
  FlightSpec fs;
  fs.profile = spec.profile;
  fs.wind = std::move(wind);
  fs.tol = spec.tol;
  CompareCase c;
  c.name = std::move(name);
  c.seed = seed;
  c.tsi = final_values(fly_with(sim, fs, Integrator::tsi));
  c.rkf = final_values(fly_with(sim, fs, Integrator::rkf56));
  c.rkf_gstop = final_values(fly_with(sim, fs, Integrator::rkf56_gstop));
  if (spec.reference) {
    const ReferenceResult ref = reference_flight(sim, fs, *spec.reference, spec.reference_tol);
    if (!ref.terminal) throw std::runtime_error("the reference did not reach a terminal event (" + ref.outcome + ")");
    c.reference = final_values(ref);
  }
  return c;
}

Figure run_figure(const Simulator& sim, const CompareSpec& spec) {
  FlightSpec fs;
  fs.profile = spec.profile;
  fs.tol = spec.figure_tol;
  fs.csv_dt = spec.figure_dt;
  const FlightResult tsi = fly_with(sim, fs, Integrator::tsi);
  const FlightResult rkf = fly_with(sim, fs, Integrator::rkf56);
  const FlightResult gst = fly_with(sim, fs, Integrator::rkf56_gstop);
  Figure f;
  f.tol = spec.figure_tol;
  f.dt = spec.figure_dt;
  f.tsi = final_values(tsi);
  f.rkf = final_values(rkf);
  f.rkf_gstop = final_values(gst);
  // The grid rows all three have (the last samples are the flights' own,
  // different, end times).
  const std::size_t n = std::min({tsi.samples.size(), rkf.samples.size(), gst.samples.size()});
  for (std::size_t i = 0; i < n; ++i) {
    const Sample &a = tsi.samples[i], &b = rkf.samples[i], &c = gst.samples[i];
    if (b.t != a.t || c.t != a.t) continue;
    f.rows.push_back({a.t, a.H, a.V, (b.H - a.H) / a.H, (b.V - a.V) / a.V, (c.H - a.H) / a.H, (c.V - a.V) / a.V});
  }
  for (const LoggedGStop& g : tsi.gstops) f.marks.push_back({g.t, "gstop", g.what});
  for (double t : tsi.reversals) f.marks.push_back({t, "reversal", "bank reversal"});
  std::stable_sort(f.marks.begin(), f.marks.end(), [](const FigureMark& a, const FigureMark& b) { return a.t < b.t; });
  return f;
}

std::string fmt_e(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%+.3e", v);
  return b;
}

void table(std::ostringstream& o, const std::string& title, const std::vector<CompareCase>& cases,
           FinalValues CompareCase::*a, FinalValues CompareCase::*b, bool b_is_reference) {
  o << title << "\n";
  char line[256];
  std::snprintf(line, sizeof line, "  %-13s %-9s", "case", "outcome");
  o << line;
  for (const char* n : kComparedNames) {
    std::snprintf(line, sizeof line, " %11s", n);
    o << line;
  }
  o << "\n";
  for (const CompareCase& c : cases) {
    const FinalValues& fb = b_is_reference ? *c.reference : c.*b;
    const auto d = relative_difference(c.*a, fb);
    std::snprintf(line, sizeof line, "  %-13s %-9s", c.name.c_str(), (c.*a).outcome.c_str());
    o << line;
    for (double v : d) o << ' ' << fmt_e(v);
    o << "\n";
  }
}

nlohmann::ordered_json diffs_json(const FinalValues& a, const FinalValues& b) {
  nlohmann::ordered_json j;
  const auto d = relative_difference(a, b);
  for (std::size_t i = 0; i < kCompared; ++i) j[kComparedNames[i]] = d[i];
  return j;
}

nlohmann::ordered_json values_json(const FinalValues& a) {
  nlohmann::ordered_json j;
  j["outcome"] = a.outcome;
  j["t"] = static_cast<double>(a.t);
  for (std::size_t i = 0; i < kCompared; ++i) j[kComparedNames[i]] = static_cast<double>(a.v[i]);
  return j;
}

}  // namespace

CompareResult run_compare(const Simulator& plain, const Simulator* wind, const CompareSpec& spec) {
  if (!spec.winds.empty() && (!wind || !wind->has_wind()))
    throw std::invalid_argument("compare: the wind cases need the wind model's kernel");
  CompareResult r;
  if (spec.no_wind_case) r.cases.push_back(run_case(plain, spec, "no wind", std::nullopt, std::nullopt));
  for (const auto& [seed, samples] : spec.winds)
    r.cases.push_back(run_case(*wind, spec, "wind seed " + std::to_string(seed), seed, samples));
  if (spec.figure) r.figure = run_figure(plain, spec);
  return r;
}

std::string compare_tables_text(const CompareResult& r, const CompareSpec& spec) {
  std::ostringstream o;
  char head[160];
  std::snprintf(head, sizeof head, "Final conditions at eps = %g, relative differences", spec.tol);
  o << head << "\n\n";
  table(o, "Table 3: (RKF5(6) without G-stop - TSI) / TSI", r.cases, &CompareCase::rkf, &CompareCase::tsi, false);
  o << "\n";
  table(o, "Table 4: (RKF5(6) with G-stop - TSI) / TSI", r.cases, &CompareCase::rkf_gstop, &CompareCase::tsi, false);
  if (spec.reference && !r.cases.empty() && r.cases.front().reference) {
    const double tol = spec.reference_tol > 0 ? spec.reference_tol : default_reference_tol(*spec.reference);
    char t[160];
    std::snprintf(t, sizeof t, " (reference: TSI in %s, tol %g)", to_string(*spec.reference), tol);
    o << "\n";
    table(o, std::string("(TSI - reference) / reference") + t, r.cases, &CompareCase::tsi, nullptr, true);
    o << "\n";
    table(o, "(RKF5(6) with G-stop - reference) / reference", r.cases, &CompareCase::rkf_gstop, nullptr, true);
    o << "\n";
    table(o, "(RKF5(6) without G-stop - reference) / reference", r.cases, &CompareCase::rkf, nullptr, true);
  }
  if (r.figure) {
    const Figure& f = *r.figure;
    char t[200];
    std::snprintf(t, sizeof t, "\nFig. 4: no wind, eps = %g, %zu grid points (dt %g s), %zu discontinuities\n", f.tol,
                  f.rows.size(), f.dt, f.marks.size());
    o << t;
    const auto a = relative_difference(f.rkf, f.tsi), b = relative_difference(f.rkf_gstop, f.tsi);
    if (!f.rows.empty()) {
      const FigureRow& last = f.rows.back();
      std::snprintf(t, sizeof t, "  at the last grid time, t = %g s:\n", last.t);
      o << t;
      o << "    (RKF5(6) without G-stop - TSI) / TSI: H " << fmt_e(last.dH_rkf) << ", V " << fmt_e(last.dV_rkf) << "\n";
      o << "    (RKF5(6) with G-stop - TSI) / TSI:    H " << fmt_e(last.dH_rkf_gstop) << ", V "
        << fmt_e(last.dV_rkf_gstop) << "\n";
    }
    // At the terminal event the flights end at slightly different times
    // (each locates d = 0.75 deg on its own trajectory), and V changes fast
    // there: the end values differ more than the trajectories at one time.
    o << "  at the terminal event (t = " << static_cast<double>(f.tsi.t) << " s for TSI):\n";
    o << "    (RKF5(6) without G-stop - TSI) / TSI: H " << fmt_e(a[0]) << ", V " << fmt_e(a[3]) << "\n";
    o << "    (RKF5(6) with G-stop - TSI) / TSI:    H " << fmt_e(b[0]) << ", V " << fmt_e(b[3]) << "\n";
  }
  return o.str();
}

nlohmann::ordered_json compare_json(const CompareResult& r, const CompareSpec& spec) {
  nlohmann::ordered_json j;
  j["tol"] = spec.tol;
  j["alpha_nodes_deg"] = spec.profile.alpha_deg;
  j["sigma_nodes_deg"] = spec.profile.sigma_deg;
  if (spec.reference) {
    j["reference"] = {{"precision", to_string(*spec.reference)},
                      {"tol", spec.reference_tol > 0 ? spec.reference_tol : default_reference_tol(*spec.reference)}};
  } else {
    j["reference"] = nullptr;
  }
  nlohmann::ordered_json cases = nlohmann::ordered_json::array();
  for (const CompareCase& c : r.cases) {
    nlohmann::ordered_json k;
    k["name"] = c.name;
    k["wind_seed"] = c.seed ? nlohmann::ordered_json(*c.seed) : nlohmann::ordered_json(nullptr);
    k["tsi"] = values_json(c.tsi);
    k["rkf56"] = values_json(c.rkf);
    k["rkf56_gstop"] = values_json(c.rkf_gstop);
    k["rkf56_vs_tsi"] = diffs_json(c.rkf, c.tsi);
    k["rkf56_gstop_vs_tsi"] = diffs_json(c.rkf_gstop, c.tsi);
    if (c.reference) {
      k["reference"] = values_json(*c.reference);
      k["tsi_vs_reference"] = diffs_json(c.tsi, *c.reference);
      k["rkf56_gstop_vs_reference"] = diffs_json(c.rkf_gstop, *c.reference);
      k["rkf56_vs_reference"] = diffs_json(c.rkf, *c.reference);
    }
    cases.push_back(k);
  }
  j["cases"] = cases;
  if (r.figure) {
    const Figure& f = *r.figure;
    double max_rkf = 0, max_gstop = 0;
    for (const FigureRow& row : f.rows) {
      max_rkf = std::max({max_rkf, std::fabs(row.dH_rkf), std::fabs(row.dV_rkf)});
      max_gstop = std::max({max_gstop, std::fabs(row.dH_rkf_gstop), std::fabs(row.dV_rkf_gstop)});
    }
    j["figure"] = {
        {"tol", f.tol},
        {"dt", f.dt},
        {"rows", f.rows.size()},
        {"discontinuities", f.marks.size()},
        {"last_grid_time", f.rows.empty() ? 0.0 : f.rows.back().t},
        {"last_grid_rkf56_vs_tsi",
         f.rows.empty() ? nlohmann::ordered_json(nullptr)
                        : nlohmann::ordered_json{{"H", f.rows.back().dH_rkf}, {"V", f.rows.back().dV_rkf}}},
        {"last_grid_rkf56_gstop_vs_tsi",
         f.rows.empty() ? nlohmann::ordered_json(nullptr)
                        : nlohmann::ordered_json{{"H", f.rows.back().dH_rkf_gstop}, {"V", f.rows.back().dV_rkf_gstop}}},
        {"final_rkf56_vs_tsi", diffs_json(f.rkf, f.tsi)},
        {"final_rkf56_gstop_vs_tsi", diffs_json(f.rkf_gstop, f.tsi)},
        {"max_abs_rkf56_vs_tsi", max_rkf},
        {"max_abs_rkf56_gstop_vs_tsi", max_gstop}};
  }
  return j;
}

void write_figure_csv(const Figure& f, const std::string& path, const std::string& marks_path) {
  std::ofstream o(path);
  if (!o) throw std::runtime_error("cannot write '" + path + "'");
  o << "t,H,V,dH_rkf56,dV_rkf56,dH_rkf56_gstop,dV_rkf56_gstop\n";
  char line[256];
  for (const FigureRow& r : f.rows) {
    std::snprintf(line, sizeof line, "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", r.t, r.H, r.V, r.dH_rkf, r.dV_rkf,
                  r.dH_rkf_gstop, r.dV_rkf_gstop);
    o << line;
  }
  if (!o) throw std::runtime_error("error writing '" + path + "'");
  std::ofstream m(marks_path);
  if (!m) throw std::runtime_error("cannot write '" + marks_path + "'");
  m << "t,kind,what\n";
  for (const FigureMark& k : f.marks) {
    std::snprintf(line, sizeof line, "%.17g,%s,\"%s\"\n", k.t, k.kind.c_str(), k.what.c_str());
    m << line;
  }
  if (!m) throw std::runtime_error("error writing '" + marks_path + "'");
}

}  // namespace taylorc::reentry

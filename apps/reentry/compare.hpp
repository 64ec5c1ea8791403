// The paper's accuracy experiments (experiments.md E4, E5; paper Tables 3-4
// and Fig. 4), run by `reentry compare`:
//   - final conditions of one optimised trajectory under several wind
//     profiles at eps = 1e-14: relative differences (RKF - TSI) / TSI of
//     H, tau, delta, V_G and the heat load Q, for RKF5(6) without G-stop
//     (Table 3) and with it (Table 4) -- and of all three against an
//     independent high-precision reference (reference.hpp), so that the
//     double-precision integrators are compared with the truth too;
//   - the no-wind trajectory at eps = 1e-15 with both integrators: relative
//     differences of H and V along the flight on a time grid, with the
//     times of the discontinuities (G-stops and bank reversals) to mark.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "apps/reentry/flight.hpp"
#include "apps/reentry/reference.hpp"

namespace taylorc::reentry {

// The compared end values: H, tau, delta, V (groundspeed), Q.
inline constexpr int kCompared = 5;
inline const std::array<const char*, kCompared> kComparedNames = {"H", "tau", "delta", "V_G", "Q"};

struct FinalValues {
  std::string outcome;
  long double t = 0;
  std::array<long double, kCompared> v{};
};
FinalValues final_values(const FlightResult& r);
FinalValues final_values(const ReferenceResult& r);
// (a - b) / b per compared value.
std::array<double, kCompared> relative_difference(const FinalValues& a, const FinalValues& b);

struct CompareCase {
  std::string name;                   // "no wind", "wind seed 3"
  std::optional<std::uint64_t> seed;  // the wind profile's seed
  FinalValues tsi, rkf, rkf_gstop;
  std::optional<FinalValues> reference;
};

struct FigureRow {
  double t, H, V;                     // TSI
  double dH_rkf, dV_rkf;              // (RKF - TSI) / TSI without G-stop
  double dH_rkf_gstop, dV_rkf_gstop;  // with G-stop
};
struct FigureMark {
  double t;
  std::string kind;  // "gstop" or "reversal"
  std::string what;
};
struct Figure {
  double tol = 0, dt = 0;
  std::vector<FigureRow> rows;
  std::vector<FigureMark> marks;
  FinalValues tsi, rkf, rkf_gstop;
};

struct CompareSpec {
  Profile profile = reference_profile();
  std::vector<std::pair<std::uint64_t, WindSamples>> winds;  // Table 3/4 cases
  bool no_wind_case = true;                                  // also the no-wind flight
  double tol = 1e-14;
  double figure_tol = 1e-15;
  double figure_dt = 2.0;  // s
  bool figure = true;
  std::optional<Precision> reference = Precision::long_double;  // none: no reference
  double reference_tol = 0;                                     // 0: default_reference_tol
};

struct CompareResult {
  std::vector<CompareCase> cases;
  std::optional<Figure> figure;
};

// `plain`: horus.ode's kernel, `wind`: horus_wind.ode's (for spec.winds).
// The reference uses the generated kernel of the same model.
CompareResult run_compare(const Simulator& plain, const Simulator* wind, const CompareSpec& spec);

// The tables as text (Tables 3 and 4 and the reference comparison).
std::string compare_tables_text(const CompareResult& r, const CompareSpec& spec);
nlohmann::ordered_json compare_json(const CompareResult& r, const CompareSpec& spec);
// t,H,V,dH_rkf56,dV_rkf56,dH_rkf56_gstop,dV_rkf56_gstop and the marks
// (t,kind,what) as two CSV files.
void write_figure_csv(const Figure& f, const std::string& path, const std::string& marks_path);

}  // namespace taylorc::reentry

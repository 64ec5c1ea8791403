// The N-body problem in the taylorc language, for the cost-as-the-model-grows
// benchmark (issue 10): body 0 of mass 1 at the origin, bodies 1..N-1 of mass
// 1e-3 on near-circular orbits of radius 1 + 0.5 i, random phases, slightly
// out of plane, G = 1. The same system as the heyoka anchor's
// nbody_model.py (heyoka's model::nbody): one row 1 / r^3 per pair, the
// accelerations as sums of m_j * d_ij * (1/r_ij^3).
//
// The phases come from a seeded std::mt19937_64 (not Python's generator), so
// the orbits differ from nbody_model.py's in phase only; write_init() gives
// nbody_heyoka this file's state, so both fly the same one.
#pragma once

#include <cmath>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace taylorc::bench {

struct NBody {
  std::string model;          // the .ode text
  std::vector<double> state;  // x, y, z, vx, vy, vz per body (as the model's defaults)
};

inline NBody nbody_model(int n) {
  std::mt19937_64 rng(static_cast<std::uint64_t>(n));
  auto uniform = [&](double lo, double hi) { return lo + (hi - lo) * std::generate_canonical<double, 53>(rng); };
  std::ostringstream o;
  o.precision(17);
  NBody out;
  o << "model nbody" << n << "\nconst G = 1.0\n";
  for (int i = 0; i < n; ++i) o << "const m" << i << " = " << (i == 0 ? "1.0" : "1e-3") << "\n";
  const char* names[] = {"x", "y", "z", "vx", "vy", "vz"};
  for (int i = 0; i < n; ++i) {
    std::vector<double> s(6, 0.0);
    if (i > 0) {
      const double a = 1.0 + 0.5 * i;
      const double th = uniform(0.0, 2.0 * M_PI);
      const double v = 1.0 / std::sqrt(a);
      s = {a * std::cos(th), a * std::sin(th), 0.01 * uniform(-1.0, 1.0), -v * std::sin(th), v * std::cos(th), 0.0};
    }
    for (int c = 0; c < 6; ++c) o << "state " << names[c] << i << " = " << s[static_cast<std::size_t>(c)] << "\n";
    out.state.insert(out.state.end(), s.begin(), s.end());
  }
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      const std::string p = std::to_string(i) + "_" + std::to_string(j);
      for (const char* c : {"x", "y", "z"}) o << "let d" << c << p << " = " << c << j << " - " << c << i << "\n";
      o << "let ir3_" << p << " = 1 / (dx" << p << "^2 + dy" << p << "^2 + dz" << p << "^2)^1.5\n";
    }
  for (int i = 0; i < n; ++i) {
    for (const char* c : {"x", "y", "z"}) o << "der " << c << i << " = v" << c << i << "\n";
    for (const char* c : {"x", "y", "z"}) {
      o << "der v" << c << i << " = G * (";
      bool first = true;
      for (int j = 0; j < n; ++j) {
        if (j == i) continue;
        const int a = std::min(i, j), b = std::max(i, j);
        const char* sign = i < j ? "+" : "-";
        if (!first || sign[0] == '-') o << (first ? "-" : std::string(" ") + sign + " ");
        first = false;
        o << "m" << j << " * d" << c << a << "_" << b << " * ir3_" << a << "_" << b;
      }
      o << ")\n";
    }
  }
  out.model = o.str();
  return out;
}

}  // namespace taylorc::bench

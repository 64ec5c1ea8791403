// Shared by the reentry test files: one HORUS simulator per (backend, model)
// for the whole test program (kernels are slow to build with the JIT), and
// wind profiles by seed.
#pragma once

#include <map>
#include <memory>
#include <tuple>

#include "apps/reentry/commands.hpp"
#include "apps/reentry/flight.hpp"
#include "apps/reentry/kernels.hpp"

namespace taylorc::reentry::testing {

inline const std::string kModels = TAYLORC_MODELS_DIR;

enum class Model { plain, wind, cartesian };

inline const Simulator& cached_simulator(Backend b, Model m) {
  static std::map<std::tuple<int, int>, std::unique_ptr<Simulator>> cache;
  auto& s = cache[{static_cast<int>(b), static_cast<int>(m)}];
  if (!s) {
    KernelRequest r;
    r.backend = b;
    r.wind = m == Model::wind;
    r.cartesian = m == Model::cartesian;
    r.order = 13;  // the JIT's shape choice only
    r.models_dir = kModels;
    s = std::make_unique<Simulator>(load_horus_kernel(r).kernel);
  }
  return *s;
}

inline WindSamples wind_of_seed(std::uint64_t seed) {
  WindChoice w;
  w.seed = seed;
  return *load_wind(w, kModels);
}

}  // namespace taylorc::reentry::testing

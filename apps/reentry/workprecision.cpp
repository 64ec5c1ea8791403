#include "apps/reentry/workprecision.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "apps/reentry/campaign_runner.hpp"
#include "apps/reentry/campaign_summary.hpp"
#include "apps/reentry/compare.hpp"
#include "apps/reentry/reference.hpp"

namespace taylorc::reentry {

namespace {

struct Method {
  Integrator integrator;
  Backend backend;
};

Method parse_method(const std::string& m) {
  if (m == "tsi-cpp") return {Integrator::tsi, Backend::cpp};
  if (m == "tsi-jit") return {Integrator::tsi, Backend::jit};
  for (Integrator i : {Integrator::rkf56, Integrator::rkf56_gstop, Integrator::dopri5, Integrator::rkf78})
    if (m == to_string(i)) return {i, Backend::cpp};
  throw std::invalid_argument("--methods: '" + m + "' (tsi-cpp, tsi-jit, rkf56, rkf56-gstop, dopri5, rkf78)");
}

template <class F>
void parallel_over(std::size_t n, int threads, const F& f) {
  tbb::task_arena arena(resolve_threads(threads));
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 1), [&](const tbb::blocked_range<std::size_t>& r) {
      for (std::size_t i = r.begin(); i < r.end(); ++i) f(i);
    });
  });
}

}  // namespace

WorkPrecisionResult compute_workprecision(const WorkPrecisionOptions& o) {
  for (const std::string& m : o.methods) (void)parse_method(m);
  CampaignOptions base = o.draw;
  base.backend = Backend::cpp;
  base.integrator = Integrator::tsi;
  base.order = 0;
  const Campaign cpp(base);
  const auto n = static_cast<std::size_t>(base.n);
  std::vector<FlightSpec> specs(n);
  for (std::size_t i = 0; i < n; ++i) specs[i] = cpp.spec(static_cast<std::int64_t>(i));

  WorkPrecisionResult out;
  out.n = base.n;
  out.reference_tol = default_reference_tol(Precision::long_double);
  std::vector<FinalValues> ref(n);
  std::vector<double> ref_cpu(n);
  parallel_over(n, o.threads, [&](std::size_t i) {
    const double c0 = thread_cpu_seconds();
    ref[i] = final_values(reference_flight(cpp.simulator(), specs[i], Precision::long_double));
    ref_cpu[i] = thread_cpu_seconds() - c0;
  });
  for (double c : ref_cpu) out.reference_cpu_s += c;

  std::unique_ptr<Campaign> jit;
  for (const std::string& name : o.methods) {
    const Method m = parse_method(name);
    if (m.backend == Backend::jit && !jit) {
      CampaignOptions j = base;
      j.backend = Backend::jit;
      jit = std::make_unique<Campaign>(j);
    }
    const Simulator& sim = m.backend == Backend::jit ? jit->simulator() : cpp.simulator();
    for (double tol : o.tols) {
      std::vector<double> err(n), cpu(n);
      std::vector<char> mismatch(n);
      parallel_over(n, o.threads, [&](std::size_t i) {
        FlightSpec s = specs[i];
        s.integrator = m.integrator;
        s.tol = tol;
        s.track = false;  // the integrator alone
        const double c0 = thread_cpu_seconds();
        FlightResult r;
        try {
          r = sim.fly(s);
        } catch (const std::exception&) {
          r.outcome = "error";
        }
        cpu[i] = thread_cpu_seconds() - c0;
        const FinalValues v = final_values(r);
        mismatch[i] = v.outcome != ref[i].outcome;
        double e = 0;
        for (double d : relative_difference(v, ref[i])) e = std::max(e, std::isfinite(d) ? std::fabs(d) : INFINITY);
        err[i] = e;
      });
      WorkPrecisionPoint p;
      p.method = name;
      p.tol = tol;
      for (std::size_t i = 0; i < n; ++i) {
        p.cpu_us += 1e6 * cpu[i] / static_cast<double>(n);
        p.mismatched += mismatch[i];
        p.error_max = std::max(p.error_max, err[i]);
      }
      std::sort(err.begin(), err.end());
      p.error_median = quantile_sorted(err, 0.5);
      out.points.push_back(p);
    }
  }
  return out;
}

nlohmann::ordered_json workprecision_json(const WorkPrecisionOptions& o, const WorkPrecisionResult& r) {
  nlohmann::ordered_json j;
  j["n"] = r.n;
  j["seed"] = o.draw.seed;
  j["wind"] = o.draw.wind;
  j["controls"] = to_string(o.draw.controls);
  j["reference"] = {{"precision", "long-double"}, {"tol", r.reference_tol}, {"cpu_s", r.reference_cpu_s}};
  j["error"] = "max over H, tau, delta, V_G, Q of |(x - ref) / ref| at the end";
  nlohmann::ordered_json pts = nlohmann::ordered_json::array();
  for (const WorkPrecisionPoint& p : r.points)
    pts.push_back({{"method", p.method},
                   {"tol", p.tol},
                   {"cpu_us", p.cpu_us},
                   {"error_median", p.error_median},
                   {"error_max", p.error_max},
                   {"mismatched", p.mismatched}});
  j["points"] = pts;
  return j;
}

}  // namespace taylorc::reentry

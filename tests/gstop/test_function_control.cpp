// EventOptions::control_functions: a live function's polynomial is held to
// the tolerance in its own units -- the size of its terms, not its distance
// to zero (EventInfo::scale_vars) -- so a crossing is located as accurately
// as the states determine it, without steps beyond the states' own.
#include <cmath>
#include <cstdint>
#include <numbers>
#include <string>
#include <vector>

#include "tests/gstop/gstop_support.hpp"

namespace taylorc {
namespace {

using gstop_test::kernel_from;
using gstop_test::times_of;
using gstop_test::tolerance;

// y = 1000 + sin t: the record event sits 0.5 above y's mean, so near its
// roots g = y - 1000.5 is small while y, which the states give to the
// tolerance relative to 1000, is not.
std::string oscillator(const std::string& event) { return "model m\nstate y = 1000\nder y = cos(t)\n" + event; }

TEST(FunctionControl, EventNearAnOffsetTakesTheStatesStepsAndItsRootsToTheirAccuracy) {
  const double t_end = 40.0;
  const auto plain = kernel_from(oscillator(""));
  const auto monitored = kernel_from(oscillator("event high: y - 1000.5 any -> record\n"));
  ASSERT_EQ(monitored->info().events.at(0).scale_vars.size(), 1u);
  for (double tol : {1e-8, 1e-15}) {
    TaylorIntegrator<double> a(*plain, tolerance(tol));
    const auto ra = a.propagate_until(t_end);
    ASSERT_EQ(ra.status, IntegratorStatus::Success);
    TaylorIntegrator<double> b(*monitored, tolerance(tol));
    const auto rb = b.propagate_until(t_end);
    ASSERT_EQ(rb.status, IntegratorStatus::Success);
    // sin t = 1/2 at pi/6 and 5 pi/6, every 2 pi.
    const double pi = std::numbers::pi;
    std::vector<double> roots;
    for (int n = 0; n < 7; ++n)
      for (double r : {pi / 6, 5 * pi / 6})
        if (r + 2 * pi * n < t_end) roots.push_back(r + 2 * pi * n);
    const auto times = times_of(b, "high");
    ASSERT_EQ(times.size(), roots.size()) << tol;
    // |dg/dt| = cos t = sqrt(3)/2 at the roots; y is good to tol * 1000.
    for (std::size_t i = 0; i < roots.size(); ++i)
      EXPECT_NEAR(times[i], roots[i], 10 * tol * 1000 / (std::sqrt(3.0) / 2)) << tol;
    // Each crossing cuts one step in two; no step is shortened besides.
    EXPECT_LE(rb.n_steps, ra.n_steps + static_cast<std::int64_t>(roots.size())) << tol;
    EXPECT_NEAR(b.state()[0], 1000 + std::sin(t_end), 10 * tol * 1000) << tol;
  }
}

}  // namespace
}  // namespace taylorc

// Options of OdeintIntegrator (odeint_adapter.hpp) and the Eq. 22 error
// checker it gives odeint's controlled steppers.
#pragma once

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>

#include "runtime/integrator/taylor_options.hpp"
#include "runtime/kernel/scalar_math.hpp"

namespace taylorc::rk {

enum class OdeintMethod { dopri5, fehlberg78 };
enum class OdeintNorm { eq22, native };

inline const char* to_string(OdeintMethod m) { return m == OdeintMethod::dopri5 ? "dopri5" : "rkf78"; }

template <class T>
struct OdeintOptions {
  T tol_abs = T(1e-10);
  T tol_rel = T(1e-10);
  Vector<T> abs_tol;  // eq22 only: per-component, override the scalars
  Vector<T> rel_tol;
  OdeintNorm norm = OdeintNorm::eq22;
  T initial_step = T(0);                // 0: automatic
  T max_step = T(0);                    // 0: none
  std::int64_t max_steps = 10'000'000;  // accepted steps per call, 0 = unlimited
  // Terminal events (`stop`) are located on the step that crossed (false:
  // they fire at its end, like the others).
  bool locate_stop_events = true;
  // Illinois iterations per located root.
  int max_iterations = 100;
  // Events per propagate call, 0 = unlimited (then TooManyEvents).
  std::int64_t max_events = 0;
  // An event whose actions only assign modes (a bank reversal) applies them
  // at every stage whose state has crossed its root -- the mode that holds
  // at each stage, as guidance logic evaluated inside a right-hand side
  // behaves (the way a user of odeint writes it) -- and fires at the end of
  // the step (logged there). false: the modes change only at the step end.
  // As RkOptions::stage_modes (StageModes, stage_modes.hpp).
  bool stage_modes = true;
  // Keep the event log.
  bool log = true;
};

namespace odeint_detail {

// Shared between the checker copies odeint makes.
template <class T>
struct NormData {
  OdeintNorm norm = OdeintNorm::eq22;
  Vector<T> abs, rel;
  bool last_nonfinite = false;
};

// An odeint ErrorChecker (the interface of default_error_checker).
template <class Value, class Algebra, class Operations>
class Eq22ErrorChecker {
 public:
  using value_type = Value;
  using algebra_type = Algebra;
  using operations_type = Operations;

  explicit Eq22ErrorChecker(std::shared_ptr<NormData<Value>> data = nullptr) : data_(std::move(data)) {}

  template <class State, class Deriv, class Err, class Time>
  value_type error(const State& x_old, const Deriv& dxdt_old, Err& x_err, Time dt) const {
    algebra_type algebra;
    return error(algebra, x_old, dxdt_old, x_err, dt);
  }

  template <class State, class Deriv, class Err, class Time>
  value_type error(algebra_type& /*algebra*/, const State& x_old, const Deriv& dxdt_old, Err& x_err, Time dt) const {
    const NormData<Value>& d = *data_;
    value_type e = value_type(0);
    bool finite = true;
    const std::size_t n = x_old.size();
    for (std::size_t i = 0; i < n; ++i) {
      const Eigen::Index k = static_cast<Eigen::Index>(i);
      value_type w;
      if (d.norm == OdeintNorm::eq22) {
        const value_type r = d.rel[k] * math::fabs(x_old[i]);
        w = r > d.abs[k] ? r : d.abs[k];
      } else {
        w = d.abs[0] + d.rel[0] * (math::fabs(x_old[i]) + math::fabs(value_type(dt)) * math::fabs(dxdt_old[i]));
      }
      const value_type q = math::fabs(x_err[i]) / w;
      if (!math::isfinite(q)) finite = false;
      else if (q > e) e = q;
    }
    data_->last_nonfinite = !finite;
    return finite ? e : math::infinity<value_type>();
  }

 private:
  std::shared_ptr<NormData<Value>> data_;
};

struct NonFiniteState {};

inline void check(bool ok, const char* what) {
  if (!ok) throw std::invalid_argument(std::string("OdeintIntegrator: ") + what);
}

// The norm of the options (std::invalid_argument for invalid tolerances).
template <class T>
std::shared_ptr<NormData<T>> make_norm(const OdeintOptions<T>& o, int n) {
  auto norm = std::make_shared<NormData<T>>();
  norm->norm = o.norm;
  if (o.norm == OdeintNorm::native) {
    check(o.abs_tol.size() == 0 && o.rel_tol.size() == 0, "native norm takes scalar tolerances");
    norm->abs = Vector<T>::Constant(1, o.tol_abs);
    norm->rel = Vector<T>::Constant(1, o.tol_rel);
  } else {
    norm->abs = o.abs_tol.size() ? o.abs_tol : Vector<T>::Constant(n, o.tol_abs);
    norm->rel = o.rel_tol.size() ? o.rel_tol : Vector<T>::Constant(n, o.tol_rel);
    check(norm->abs.size() == n && norm->rel.size() == n, "tolerance vectors need one entry per state");
  }
  for (Eigen::Index i = 0; i < norm->abs.size(); ++i)
    check(norm->abs[i] > T(0) && norm->rel[i] >= T(0), "tolerances: abs > 0, rel >= 0");
  // Far below the rounding unit odeint's controller cannot meet the test
  // and keeps shrinking steps that still move t (near t = 0: millions of
  // them) instead of failing.
  const T floor = math::epsilon<T>() / T(32);
  for (Eigen::Index i = 0; i < norm->rel.size(); ++i)
    if (norm->rel[i] > T(0) && norm->rel[i] < floor)
      throw std::invalid_argument(
          std::string("OdeintIntegrator: relative tolerances below eps/32 are out of reach in ") +
          (sizeof(T) == sizeof(double) ? "double" : "this number type"));
  return norm;
}

}  // namespace odeint_detail

}  // namespace taylorc::rk

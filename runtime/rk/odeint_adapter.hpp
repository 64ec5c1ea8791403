// boost::odeint baselines on a Kernel<T>'s right-hand side: the controlled
// steppers a user would pick, runge_kutta_dopri5 (Dormand-Prince 5(4), FSAL)
// and runge_kutta_fehlberg78 (Fehlberg 7(8)), driven by integrate_adaptive
// (propagate_until) and integrate_times (propagate_grid: the controlled
// stepper steps exactly onto every grid time). No G-stop: the right-hand
// side is KernelRhs::eval_selected, i.e. every stage evaluates the model
// with the branch/segment its own state selects -- the same function
// RkfIntegrator integrates without G-stop. Model events are not handled.
//
// Tolerances (OdeintNorm):
//   - eq22 (default): a custom odeint ErrorChecker with exactly the Eq. 22
//     norm of TaylorIntegrator and RkfIntegrator,
//         E = max_i |err_i| / max(rel_i |x_old,i|, abs_i),
//     scalar or per-component tolerances; a non-finite error is E = inf (the
//     step is rejected, odeint's own checker would accept a NaN step);
//   - native: odeint's default_error_checker formula with the scalars,
//         E = max_i |err_i| / (abs + rel (|x_old,i| + |dt| |dxdt_old,i|)),
//     as make_controlled(abs, rel, stepper) builds it (a_x = a_dxdt = 1):
//     looser than Eq. 22 by up to a factor 2 + |dt f / x|.
// The step-size policy is odeint's own (default_step_adjuster: shrink
// 0.9 E^(-1/(q-1)) >= 0.2, grow 0.9 E^(-1/p) <= 5 when E < 0.5), q the error
// order, p the stepper order; the first step is the Hairer-Norsett-Wanner
// estimate (starting_step.hpp, one extra evaluation), as RkfIntegrator's.
//
// Counts: n_rhs is exact (KernelRhs::calls); n_steps is odeint's accepted
// step count; n_rejected is derived from the evaluations per attempt
// (dopri5: 6 after the first f; rkf78: 13, odeint re-evaluates f(x) on a
// retry). The header is self-contained (Boost headers, runtime); link
// Boost::headers.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <boost/numeric/odeint/integrate/integrate_adaptive.hpp>
#include <boost/numeric/odeint/integrate/integrate_times.hpp>
#include <boost/numeric/odeint/stepper/controlled_runge_kutta.hpp>
#include <boost/numeric/odeint/stepper/runge_kutta_dopri5.hpp>
#include <boost/numeric/odeint/stepper/runge_kutta_fehlberg78.hpp>

#include "runtime/rk/kernel_rhs.hpp"
#include "runtime/rk/rk_options.hpp"
#include "runtime/rk/starting_step.hpp"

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
  T initial_step = T(0);  // 0: automatic
  T max_step = T(0);      // 0: none (default_step_adjuster's max_dt)
  std::int64_t max_steps = 10'000'000;  // accepted steps per call, 0 = unlimited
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
  value_type error(algebra_type& /*algebra*/, const State& x_old, const Deriv& dxdt_old, Err& x_err,
                   Time dt) const {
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

struct MaxStepsReached {};
struct NonFiniteState {};

}  // namespace odeint_detail

template <class T>
class OdeintIntegrator {
 public:
  using state_type = std::vector<T>;

  OdeintIntegrator(const Kernel<T>& kernel, OdeintMethod method, OdeintOptions<T> options = {})
      : rhs_(kernel), method_(method), options_(std::move(options)) {
    n_ = rhs_.n_states();
    norm_ = std::make_shared<odeint_detail::NormData<T>>();
    norm_->norm = options_.norm;
    if (options_.norm == OdeintNorm::native) {
      check(options_.abs_tol.size() == 0 && options_.rel_tol.size() == 0, "native norm takes scalar tolerances");
      norm_->abs = Vector<T>::Constant(1, options_.tol_abs);
      norm_->rel = Vector<T>::Constant(1, options_.tol_rel);
    } else {
      norm_->abs = options_.abs_tol.size() ? options_.abs_tol : Vector<T>::Constant(n_, options_.tol_abs);
      norm_->rel = options_.rel_tol.size() ? options_.rel_tol : Vector<T>::Constant(n_, options_.tol_rel);
      check(norm_->abs.size() == n_ && norm_->rel.size() == n_, "tolerance vectors need one entry per state");
    }
    for (Eigen::Index i = 0; i < norm_->abs.size(); ++i)
      check(norm_->abs[i] > T(0) && norm_->rel[i] >= T(0), "tolerances: abs > 0, rel >= 0");
    x_.assign(static_cast<std::size_t>(n_), T(0));
    f_.assign(static_cast<std::size_t>(n_), T(0));
    y_.assign(static_cast<std::size_t>(n_), T(0));
    f1_.assign(static_cast<std::size_t>(n_), T(0));
    scale_.assign(static_cast<std::size_t>(n_), T(0));
    rhs_.kernel().initial_state(rhs_.params().size() ? rhs_.params().data() : nullptr, x_.data());
  }

  void set_time(T t) { t_ = t; }
  void set_state(const Vector<T>& x) {
    check(x.size() == n_, "state size differs from the kernel's n_states");
    for (int i = 0; i < n_; ++i) x_[static_cast<std::size_t>(i)] = x[i];
  }
  void set_params(const Vector<T>& p) { rhs_.set_params(p.data(), p.size()); }
  void set_modes(const Vector<T>& m) { rhs_.set_modes(m.data(), m.size()); }
  void set_table(int i, std::shared_ptr<const tables::Table> table) { rhs_.set_table(i, std::move(table)); }
  void set_table(const std::string& name, std::shared_ptr<const tables::Table> table) {
    rhs_.set_table(name, std::move(table));
  }

  T time() const { return t_; }
  Vector<T> state() const {
    Vector<T> v(n_);
    for (int i = 0; i < n_; ++i) v[i] = x_[static_cast<std::size_t>(i)];
    return v;
  }
  const state_type& raw_state() const { return x_; }
  OdeintMethod method() const { return method_; }
  const KernelRhs<T>& rhs() const { return rhs_; }

  RkResult<T> propagate_until(T t_end) {
    RkResult<T> r;
    r.t = t_;
    if (!math::isfinite(t_end)) {
      r.status = IntegratorStatus::InvalidInput;
      return r;
    }
    if (t_end == t_) return r;
    std::vector<T> times{t_, t_end};
    return run(times, nullptr, r);
  }

  // Steps exactly onto every grid time (integrate_times).
  RkGridResult<T> propagate_grid(const std::vector<T>& grid) {
    RkGridResult<T> out;
    out.t = t_;
    bool valid = !grid.empty();
    for (std::size_t j = 0; valid && j < grid.size(); ++j) valid = math::isfinite(grid[j]);
    const T dir = valid && grid.back() < t_ ? T(-1) : T(1);
    if (valid) valid = dir * (grid.front() - t_) >= T(0);
    for (std::size_t j = 1; valid && j < grid.size(); ++j) valid = dir * (grid[j] - grid[j - 1]) >= T(0);
    if (!valid) {
      out.status = IntegratorStatus::InvalidInput;
      return out;
    }
    out.states.resize(static_cast<Eigen::Index>(grid.size()), n_);
    std::vector<T> times;
    times.reserve(grid.size() + 1);
    times.push_back(t_);
    for (T g : grid) times.push_back(g);
    std::size_t filled = 0;
    auto observe = [&](const state_type& x, T t) {
      // integrate_times reports the start too; grid points equal to the
      // start are reported once each by the times vector.
      (void)t;
      if (filled < grid.size() + 1) {
        if (filled > 0)
          for (int i = 0; i < n_; ++i)
            out.states(static_cast<Eigen::Index>(filled - 1), i) = x[static_cast<std::size_t>(i)];
        ++filled;
      }
    };
    RkResult<T>& r = out;
    run(times, observe, r);
    out.states.conservativeResize(static_cast<Eigen::Index>(filled > 0 ? filled - 1 : 0), n_);
    return out;
  }

 private:
  static void check(bool ok, const char* what) {
    if (!ok) throw std::invalid_argument(std::string("OdeintIntegrator: ") + what);
  }

  template <class Stepper>
  using controlled = boost::numeric::odeint::controlled_runge_kutta<
      Stepper,
      odeint_detail::Eq22ErrorChecker<T, typename Stepper::algebra_type, typename Stepper::operations_type>,
      boost::numeric::odeint::default_step_adjuster<T, T>>;

  // times[0] is the start; with `observe` every time is observed, else the
  // run is one integrate_adaptive to times.back().
  RkResult<T> run(const std::vector<T>& times, std::function<void(const state_type&, T)> observe, RkResult<T>& r) {
    const std::int64_t calls0 = rhs_.calls();
    const T t0 = times.front(), t1 = times.back();
    const int direction = t1 < t0 ? -1 : 1;
    auto system = [this](const state_type& x, state_type& dxdt, T t) {
      rhs_.eval_selected(t, x.data(), dxdt.data());
    };
    // First step.
    T dt = options_.initial_step;
    if (!(dt > T(0))) {
      rhs_.eval_selected(t0, x_.data(), f_.data());
      for (int i = 0; i < n_; ++i) {
        const std::size_t k = static_cast<std::size_t>(i);
        const Eigen::Index e = options_.norm == OdeintNorm::eq22 ? i : 0;
        const T rel = norm_->rel[e] * math::fabs(x_[k]);
        scale_[k] = rel > norm_->abs[e] ? rel : norm_->abs[e];
      }
      const int order = method_ == OdeintMethod::dopri5 ? 5 : 7;
      dt = starting_step(n_, x_.data(), f_.data(), scale_.data(), order, direction, math::fabs(t1 - t0), t0,
                         y_.data(), f1_.data(), [this](T t, const T* y, T* f) { rhs_.eval_selected(t, y, f); });
    }
    if (options_.max_step > T(0) && dt > options_.max_step) dt = options_.max_step;
    dt = direction > 0 ? dt : -dt;
    const std::int64_t calls_start = rhs_.calls();

    std::int64_t steps = 0;
    auto observer = [&](const state_type& x, T t) {
      for (int i = 0; i < n_; ++i)
        if (!math::isfinite(x[static_cast<std::size_t>(i)])) throw odeint_detail::NonFiniteState{};
      if (observe) observe(x, t);
      else if (options_.max_steps != 0 && steps++ > options_.max_steps) throw odeint_detail::MaxStepsReached{};
    };
    namespace ode = boost::numeric::odeint;
    const T max_dt = options_.max_step;
    std::size_t n_steps = 0;
    state_type x = x_;
    try {
      if (method_ == OdeintMethod::dopri5) {
        using S = ode::runge_kutta_dopri5<state_type, T, state_type, T>;
        controlled<S> stepper{typename controlled<S>::error_checker_type(norm_),
                              ode::default_step_adjuster<T, T>(max_dt)};
        n_steps = observe ? ode::integrate_times(boost::ref(stepper), system, x, times.begin(), times.end(), dt,
                                                 observer)
                          : ode::integrate_adaptive(boost::ref(stepper), system, x, t0, t1, dt, observer);
      } else {
        using S = ode::runge_kutta_fehlberg78<state_type, T, state_type, T>;
        controlled<S> stepper{typename controlled<S>::error_checker_type(norm_),
                              ode::default_step_adjuster<T, T>(max_dt)};
        n_steps = observe ? ode::integrate_times(boost::ref(stepper), system, x, times.begin(), times.end(), dt,
                                                 observer)
                          : ode::integrate_adaptive(boost::ref(stepper), system, x, t0, t1, dt, observer);
      }
      r.status = IntegratorStatus::Success;
      x_ = x;
      t_ = t1;
    } catch (const odeint_detail::NonFiniteState&) {
      r.status = IntegratorStatus::NonFinite;
    } catch (const odeint_detail::MaxStepsReached&) {
      r.status = IntegratorStatus::MaxSteps;
    } catch (const ode::step_adjustment_error&) {
      r.status = norm_->last_nonfinite ? IntegratorStatus::NonFinite : IntegratorStatus::StepTooSmall;
    } catch (const ode::no_progress_error&) {
      r.status = IntegratorStatus::MaxSteps;
    }
    r.t = t_;
    r.n_steps = static_cast<std::int64_t>(n_steps);
    r.n_rhs = rhs_.calls() - calls0;
    const std::int64_t stepping = rhs_.calls() - calls_start;
    const std::int64_t attempts = method_ == OdeintMethod::dopri5 ? (stepping - 1) / 6 : stepping / 13;
    r.n_rejected = r.status == IntegratorStatus::Success && attempts > r.n_steps ? attempts - r.n_steps : 0;
    return r;
  }

  KernelRhs<T> rhs_;
  OdeintMethod method_;
  OdeintOptions<T> options_;
  int n_ = 0;
  std::shared_ptr<odeint_detail::NormData<T>> norm_;
  T t_ = T(0);
  state_type x_, f_, y_, f1_, scale_;
};

}  // namespace taylorc::rk

// boost::odeint baselines on a Kernel<T>'s right-hand side: the controlled
// steppers a user would pick, runge_kutta_dopri5 (Dormand-Prince 5(4), FSAL)
// and runge_kutta_fehlberg78 (Fehlberg 7(8)), with the model's events
// handled as a user of odeint would handle them -- by looking at the event
// functions after every step. No G-stop.
//
//     rk::OdeintOptions<double> o;
//     o.tol_abs = o.tol_rel = 1e-10;
//     rk::OdeintIntegrator<double> ode(kernel, rk::OdeintMethod::dopri5, o);
//     auto r = ode.propagate_until(1e4);    // Success at 1e4, or Stopped
//     // ode.outcome(r), ode.event_log(), r.n_steps, r.n_rejected, r.n_rhs
//
// The right-hand side is KernelRhs::eval_selected: every stage evaluates the
// model with the branch/segment its own state selects and -- with
// options.stage_modes (default) -- with the modes its own state implies: an
// event that only assigns modes (a bank reversal) whose function has crossed
// at that stage's state applies its assignment for that stage (StageModes,
// stage_modes.hpp: the same function RkfIntegrator integrates without G-stop;
// stage_modes = false: the modes of the step start). Breakpoints, knots and
// mode changes are stepped over; the error there is limited by the jumps
// and by how well the embedded estimate sees them (dopri5's sees a jump of
// f inside a step and shrinks the step onto it; rkf78's, like RKF5(6)'s,
// err = 41/840 h (k1 + k11 - k12 - k13) with stages 1, 12 at the step start
// and 11, 13 at its end, does not: the jump cancels).
//
// Stepping (step, propagate_until, and propagate_grid for models with
// events): one accepted step is odeint's controlled try_step loop,
// controlled_runge_kutta<stepper, Eq22ErrorChecker, default_step_adjuster>
// ::try_step(system, x, dxdt, t, x_new[, dxdt_new], dt) repeated until it
// succeeds, exactly as integrate_times drives it: a step clipped to
// |max_h| (or to the target time, or options.max_step, applied here as a
// bound on |h| in either direction) keeps the controller's step for the
// next one (dt = max_abs(dt, dt_proposed)), a rejection continues from the
// reduced step; 500 rejections in a row (odeint's failed_step_checker), or
// a step that no longer changes t, end it with StepTooSmall (NonFinite if
// a non-finite error estimate forced them). dxdt at the step start is the
// integrator's: for dopri5 the FSAL derivative the stepper returns, for
// rkf78 one evaluation at the new point (which also gives the event
// functions there), so a rejected rkf78 attempt costs 12 evaluations, not
// 13. propagate_until lands exactly on t_end. After a step rhs()'s tape
// holds the kernel's values at the new point (before any action).
//
// Model events (KernelInfo::events) at the step ends: after every accepted
// step each event function (its tape row, read from the evaluation at the
// new point) is compared with its sign at the step start; a sign change in
// the event's direction (up/down as t increases) means it fired in the
// step (an exact zero at the end counts as crossed; a function that
// crosses and crosses back within a step is not seen; a function that
// starts exactly on zero takes the sign of its motion, from an order-1
// evaluation, and does not fire there).
//   - Terminal events (an action `stop`), with options.locate_stop_events
//     (default): located on the step. The root of
//         g(s) = the event function at the solution of one fixed step of
//                size s from the step start (the underlying stepper's
//                do_step; dopri5: 6 evaluations, rkf78: 13 per sample)
//     is found by the Illinois variant of false position on the sign-change
//     bracket [0, h], to rounding (|g| within 4 eps of the larger of its
//     values at the step's ends, or the bracket within the time
//     resolution, 8 eps (|t| + |s|): the cut is then the sample on the
//     crossed side). With several terminal events crossing,
//     the earliest root wins; the integration ends there: the state is the
//     one of that fixed step, status Stopped, stop_event set. The other
//     events whose functions have crossed by the cut fire with it.
//   - Every other event (and terminal ones without locate_stop_events)
//     fires at the end of the step that crossed: every assignment value
//     from one Kernel::action_values call at the post-step state, then the
//     actions in the listed order (STATE = v, MODE = v, record, stop), as
//     RkfIntegrator without G-stop. The next step starts with the new state
//     and modes (f evaluated afresh). A mode-only event has, with
//     stage_modes, already set its modes in the stages past its root; with
//     stage_modes = false its mode change takes effect up to a step late,
//     and the error it causes is not controlled by the tolerance: on HORUS
//     at 1e-10 the reversals then come 1.5-3.4 s (dopri5) and 8-27 s
//     (rkf78) late (tests/rk/test_odeint_events.cpp).
// The log (event_log) has one EventRecord per fired event in
// TaylorIntegrator's form (kind user, its time the step end or the cut,
// crossing +1/-1); there are no G-stops (gstop_count of piecewise and table
// are 0).
//
// propagate_grid on a model without events keeps odeint's integrate_times
// (the controlled stepper steps exactly onto every grid time, its own loop
// and counts, n_rejected derived from the evaluations: dopri5 6 per attempt
// after the first f, rkf78 13); with events it is propagate_until to each
// grid time in turn (the step semantics above).
//
// Tolerances (OdeintNorm; a relative tolerance below eps/32, which the
// controller cannot meet, is std::invalid_argument):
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
// estimate (starting_step.hpp, one extra evaluation), as RkfIntegrator's,
// unless options.initial_step; set_time/set_state and a change of direction
// start it afresh.
//
// Counts: n_rhs and rhs_evaluations() are exact (KernelRhs::calls; a stage
// whose modes differ from the previous stage's costs a second call), n_steps
// the accepted steps, n_rejected the rejected try_step attempts,
// n_locate_rhs the evaluations spent locating terminal events. No
// allocation per step (buffers and odeint's temporaries are sized at
// construction; the event log grows per event). The header is
// self-contained (Boost headers, runtime); link Boost::headers. The kernel
// must outlive the integrator; one integrator per thread.
#pragma once

#include <algorithm>
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include <boost/numeric/odeint/integrate/integrate_times.hpp>
#include <boost/numeric/odeint/stepper/controlled_runge_kutta.hpp>
#include <boost/numeric/odeint/stepper/runge_kutta_dopri5.hpp>
#include <boost/numeric/odeint/stepper/runge_kutta_fehlberg78.hpp>

#include "runtime/rk/odeint_options.hpp"

#include "runtime/integrator/grid.hpp"
#include "runtime/rk/kernel_rhs.hpp"
#include "runtime/rk/rk_options.hpp"
#include "runtime/rk/stage_modes.hpp"
#include "runtime/rk/starting_step.hpp"

namespace taylorc::rk {

template <class T>
class OdeintIntegrator {
 public:
  using state_type = std::vector<T>;

  // Time 0, parameters and modes at the kernel's defaults, the state at the
  // kernel's initial state for them. Throws std::invalid_argument for
  // invalid tolerances or an inconsistent KernelInfo.
  OdeintIntegrator(const Kernel<T>& kernel, OdeintMethod method, OdeintOptions<T> options = {})
      : rhs_(kernel, "OdeintIntegrator", options.log),
        method_(method),
        options_(std::move(options)),
        n_(rhs_.n_states()),
        n_ev_(static_cast<int>(kernel.info().events.size())),
        stage_modes_(kernel.info(), options_.stage_modes),
        norm_(odeint_detail::make_norm(options_, n_)),
        dopri5_(typename Controlled<Dopri5>::error_checker_type(norm_)),
        rkf78_(typename Controlled<Rkf78>::error_checker_type(norm_)) {
    odeint_detail::check(options_.max_steps >= 0 && options_.max_events >= 0 && options_.max_iterations >= 1,
                         "counts must be >= 0 (max_iterations >= 1)");
    odeint_detail::check(math::isfinite(options_.initial_step) && options_.initial_step >= T(0) &&
                             math::isfinite(options_.max_step) && options_.max_step >= T(0),
                         "step bounds must be finite and >= 0");
    const std::size_t n = static_cast<std::size_t>(n_), ne = static_cast<std::size_t>(n_ev_);
    for (state_type* v : {&x_, &f_, &y_, &f1_, &scale_}) v->assign(n, T(0));
    for (Slot& s : slots_) {
      s.x.assign(n, T(0));
      s.f.assign(n, T(0));
      s.g.assign(ne, T(0));
    }
    g0_.assign(ne, T(0));
    sig_.assign(ne, 0);
    firing_.assign(ne, discontinuity::Firing{});
    state_ = Vector<T>::Zero(n_);
    // odeint's temporaries, sized once.
    if (method_ == OdeintMethod::dopri5) {
      dopri5_.adjust_size(x_);
      dopri5_.stepper().adjust_size(x_);  // the FSAL controller's adjust_size leaves it out
    } else {
      rkf78_.adjust_size(x_);
    }
    rhs_.kernel().initial_state(rhs_.params().size() ? rhs_.params().data() : nullptr, x_.data());
    sync_state();
  }

  void set_time(T t) {
    t_ = t;
    invalidate();
    dt_ = T(0);
  }
  void set_state(const Vector<T>& x) {
    odeint_detail::check(x.size() == n_, "state size differs from the kernel's n_states");
    for (int i = 0; i < n_; ++i) x_[static_cast<std::size_t>(i)] = x[i];
    sync_state();
    invalidate();
    dt_ = T(0);
  }
  // Sizes must match the kernel's (std::invalid_argument otherwise); any
  // contiguous vector: Vector<T>, std::vector<T>, an Eigen::Map.
  template <class V>
  void set_params(const V& p) {
    rhs_.set_params(p.data(), static_cast<Eigen::Index>(p.size()));
    invalidate();
  }
  template <class V>
  void set_modes(const V& m) {
    rhs_.set_modes(m.data(), static_cast<Eigen::Index>(m.size()));
    invalidate();
  }
  // Table data by index or name (KernelInfo::tables); must be given before
  // the first step (std::logic_error otherwise).
  void set_table(int i, std::shared_ptr<const tables::Table> table) {
    rhs_.set_table(i, std::move(table));
    invalidate();
  }
  void set_table(int i, tables::Table table) { set_table(i, std::make_shared<const tables::Table>(std::move(table))); }
  void set_table(const std::string& name, std::shared_ptr<const tables::Table> table) {
    rhs_.set_table(name, std::move(table));
    invalidate();
  }
  void set_table(const std::string& name, tables::Table table) {
    set_table(name, std::make_shared<const tables::Table>(std::move(table)));
  }

  T time() const { return t_; }
  const Vector<T>& state() const { return state_; }
  const state_type& raw_state() const { return x_; }
  const Vector<T>& params() const { return rhs_.params(); }
  const Vector<T>& modes() const { return rhs_.modes(); }
  const OdeintOptions<T>& options() const { return options_; }
  const KernelInfo& info() const { return rhs_.info(); }
  OdeintMethod method() const { return method_; }
  const KernelRhs<T>& rhs() const { return rhs_; }
  // Inputs of a kernel call at the current time and state (for outputs).
  StepInputs<T> step_inputs() const { return rhs_.inputs(t_); }
  // The magnitude of the controller's next step (0: none yet).
  T next_step() const { return math::fabs(dt_); }

  // One accepted step in the direction of max_h's sign, |h| <= |max_h| (the
  // rejected attempts it needs included), then the events (see the file
  // comment). max_h = 0 or NaN: InvalidInput.
  StepResult<T> step(T max_h = math::infinity<T>()) {
    if (!(max_h == max_h) || max_h == T(0)) return {IntegratorStatus::InvalidInput, T(0), t_};
    rhs_.require_tables();
    bool lands = false;
    return advance(max_h > T(0) ? 1 : -1, math::fabs(max_h), nullptr, lands);
  }

  // Steps until t_end (either direction); time() == t_end exactly on
  // Success, else where it stopped (Stopped: on the terminal event).
  RkResult<T> propagate_until(T t_end) {
    rhs_.require_tables();
    RkResult<T> r;
    r.t = t_;
    if (!math::isfinite(t_end)) {
      r.status = IntegratorStatus::InvalidInput;
      return r;
    }
    const std::int64_t rhs0 = rhs_.calls(), rej0 = total_rejected_, loc0 = locate_calls_;
    const int direction = t_end < t_ ? -1 : 1;
    r.min_h = math::infinity<T>();
    while (t_ != t_end) {
      if (options_.max_steps != 0 && r.n_steps >= options_.max_steps) {
        r.status = IntegratorStatus::MaxSteps;
        break;
      }
      bool lands = false;
      const StepResult<T> s = advance(direction, math::fabs(t_end - t_), &t_end, lands);
      discontinuity::count_step(r, s);
      if (!discontinuity::continues(r, s, options_.max_events)) break;
    }
    if (r.n_steps == 0) r.min_h = T(0);
    r.t = t_;
    r.n_rhs = rhs_.calls() - rhs0;
    r.n_rejected = total_rejected_ - rej0;
    r.n_locate_rhs = locate_calls_ - loc0;
    return r;
  }

  // The state at every grid time (finite, monotone, from the current time
  // on; else InvalidInput), stepping exactly onto each (see the file
  // comment); only the points reached are filled.
  RkGridResult<T> propagate_grid(const std::vector<T>& grid) {
    RkGridResult<T> out;
    out.t = t_;
    if (grid_direction(grid, [this](T t) { return t - t_; }) == 0) {
      out.status = IntegratorStatus::InvalidInput;
      return out;
    }
    out.states.resize(static_cast<Eigen::Index>(grid.size()), n_);
    if (n_ev_ > 0) {
      std::size_t filled = 0;
      for (; filled < grid.size(); ++filled) {
        const RkResult<T> r = propagate_until(grid[filled]);
        accumulate<T>(out, r);
        if (r.status != IntegratorStatus::Success) break;
        out.states.row(static_cast<Eigen::Index>(filled)) = state_.transpose();
      }
      out.states.conservativeResize(static_cast<Eigen::Index>(filled), n_);
      return out;
    }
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

  // Since construction: kernel calls, accepted steps, rejected attempts.
  std::int64_t rhs_evaluations() const { return rhs_.calls(); }
  std::int64_t accepted_steps() const { return total_steps_; }
  std::int64_t rejected_steps() const { return total_rejected_; }

  // Every fired event since construction or clear_event_log(), in time
  // order, in TaylorIntegrator's form.
  const std::vector<EventRecord<T>>& event_log() const { return rhs_.discrete().log; }
  void clear_event_log() { rhs_.discrete().log.clear(); }
  // Fired events (kind user); 0 for piecewise and table: no G-stops.
  std::int64_t gstop_count(EventKind kind) const { return rhs_.discrete().counts[static_cast<std::size_t>(kind)]; }
  std::string event_name(const EventRecord<T>& r) const { return rhs_.layer().name(r); }
  std::string outcome(IntegratorStatus status, int stop_event) const {
    return rhs_.layer().outcome(status, stop_event);
  }
  template <class Result>
  std::string outcome(const Result& r) const {
    return outcome(r.status, r.stop_event);
  }

 private:
  using Dopri5 = boost::numeric::odeint::runge_kutta_dopri5<state_type, T, state_type, T>;
  using Rkf78 = boost::numeric::odeint::runge_kutta_fehlberg78<state_type, T, state_type, T>;
  template <class Stepper>
  using Controlled = boost::numeric::odeint::controlled_runge_kutta<
      Stepper, odeint_detail::Eq22ErrorChecker<T, typename Stepper::algebra_type, typename Stepper::operations_type>,
      boost::numeric::odeint::default_step_adjuster<T, T>>;
  // odeint's failed_step_checker: rejections in a row before giving up.
  static constexpr int kMaxRejections = 500;

  // The odeint system: x' = f(t, x), eval.
  struct System {
    OdeintIntegrator* self;
    void operator()(const state_type& x, state_type& dxdt, T t) const { self->eval(t, x.data(), dxdt.data()); }
  };
  // The end of a step of size s from the current point: state, f and the
  // event functions there.
  struct Slot {
    T s = T(0);
    state_type x, f;
    std::vector<T> g;
  };

  void invalidate() {
    have_f_ = false;
    stage_modes_.begin_attempt();
  }
  void sync_state() {
    for (int i = 0; i < n_; ++i) state_[i] = x_[static_cast<std::size_t>(i)];
  }
  static int sign_of(T v) { return v > T(0) ? 1 : (v < T(0) ? -1 : 0); }
  static bool strictly_between(T x, T a, T b) { return (x - a) * (x - b) < T(0); }

  void read_events(std::vector<T>& g) const {
    for (int j = 0; j < n_ev_; ++j)
      g[static_cast<std::size_t>(j)] = rhs_.value(info().events[static_cast<std::size_t>(j)].var);
  }

  // Event j's crossing (+1 up, -1 down in time) from its sign at the step
  // start to value v, 0 if none in its direction.
  int crossing(int j, T v) const {
    return rhs_.layer().event_crossing(j, sig_[static_cast<std::size_t>(j)], v, direction_);
  }

  // f at a stage of the current step: KernelRhs::eval_selected, with the
  // modes that hold at (t, x) (stage_modes).
  // A crossing seen at a stage is latched for the attempt
  // (StageModes::crossed_in_attempt).
  void eval(T t, const T* x, T* f, int order = 0) {
    stage_modes_.eval(rhs_, t, x, f, order, [this](int j, T g) { return crossing(j, g); });
  }

  // f, the event functions and their signs at the current point (an order-1
  // call when there are events: a function on zero takes its motion's sign);
  // its modes are the step's.
  IntegratorStatus start_point() {
    stage_modes_.begin_step(rhs_);
    rhs_.eval_selected(t_, x_.data(), f_.data(), n_ev_ > 0 ? 1 : 0);
    for (std::size_t i = 0; i < x_.size(); ++i)
      if (!math::isfinite(x_[i]) || !math::isfinite(f_[i])) return IntegratorStatus::NonFinite;
    read_events(g0_);
    for (int j = 0; j < n_ev_; ++j) {
      const std::size_t k = static_cast<std::size_t>(j);
      const T motion = rhs_.derivative(info().events[k].var) * T(direction_);
      // An event just fired on a stage's crossing may keep the sign after it.
      if (!stage_modes_.keeps_sign_after(j, sign_of(motion), sig_[k]))
        sig_[k] = g0_[k] != T(0) ? sign_of(g0_[k]) : sign_of(motion);
    }
    stage_modes_.begin_attempt();
    have_f_ = true;
    return IntegratorStatus::Success;
  }

  // The first step's magnitude (f_ at the current point), at most `bound`
  // for the estimate's trial point.
  T first_step(T bound) {
    if (options_.initial_step > T(0)) return options_.initial_step;
    for (int i = 0; i < n_; ++i) {
      const std::size_t k = static_cast<std::size_t>(i);
      const Eigen::Index e = options_.norm == OdeintNorm::eq22 ? i : 0;
      const T rel = norm_->rel[e] * math::fabs(x_[k]);
      scale_[k] = rel > norm_->abs[e] ? rel : norm_->abs[e];
    }
    const int order = method_ == OdeintMethod::dopri5 ? 5 : 7;
    return starting_step(n_, x_.data(), f_.data(), scale_.data(), order, direction_, bound, t_, y_.data(), f1_.data(),
                         [this](T t, const T* y, T* f) { eval(t, y, f); });
  }

  // One controlled try_step from the current point into `end` (dopri5: f
  // there too); dt is odeint's next proposal afterwards.
  bool try_step(T& dt, Slot& end) {
    namespace ode = boost::numeric::odeint;
    stage_modes_.begin_attempt();
    T t = t_;
    const ode::controlled_step_result res = method_ == OdeintMethod::dopri5
                                                ? dopri5_.try_step(System{this}, x_, f_, t, end.x, end.f, dt)
                                                : rkf78_.try_step(System{this}, x_, f_, t, end.x, dt);
    return res == ode::success;
  }

  // One fixed step of size s from the current point (the underlying
  // stepper's do_step), f and the event functions at its end.
  void sample(T s, Slot& slot) {
    if (method_ == OdeintMethod::dopri5) {
      dopri5_.stepper().do_step(System{this}, x_, f_, t_, slot.x, slot.f, s);
    } else {
      rkf78_.stepper().do_step(System{this}, x_, f_, t_, slot.x, s);
      eval(t_ + s, slot.x.data(), slot.f.data());
    }
    slot.s = s;
    read_events(slot.g);
    last_evaluated_ = &slot;
  }

  // Event j's root on the step to `bound` (crossed there): Illinois on the
  // sign-change bracket, to rounding. The slot of the cut.
  Slot* locate(int j, Slot* bound) {
    const std::int64_t calls0 = rhs_.calls();
    const std::size_t k = static_cast<std::size_t>(j);
    const int inside = sig_[k];
    T a = T(0), fa = g0_[k], b = bound->s, fb = bound->g[k];
    const T tol = T(4) * math::epsilon<T>() * (math::fabs(fa) > math::fabs(fb) ? math::fabs(fa) : math::fabs(fb));
    Slot* out = bound;  // the newest sample on the crossed side
    Slot* result = fb == T(0) || math::fabs(fb) <= tol ? bound : nullptr;
    int side = 0;  // the end the last sample replaced: -1 a, +1 b
    T no_value = math::quiet_nan<T>();
    for (int it = 0; !result && it < options_.max_iterations; ++it) {
      if (math::fabs(b - a) <= T(8) * math::epsilon<T>() * (math::fabs(t_) + math::fabs(b))) break;
      // False position (after a sample without a value: halfway to it).
      T c = no_value == no_value ? a + (no_value - a) / T(2) : b - fb * (b - a) / (fb - fa);
      if (!strictly_between(c, a, b)) c = a + (b - a) / T(2);
      no_value = math::quiet_nan<T>();
      Slot* cur = out == &slots_[1] ? &slots_[2] : &slots_[1];
      sample(c, *cur);
      const T fc = cur->g[k];
      if (!(fc == fc)) {
        no_value = c;
        continue;
      }
      if (fc == T(0) || math::fabs(fc) <= tol) {
        result = cur;
      } else if (sign_of(fc) == inside) {
        a = c;
        fa = fc;
        if (side < 0) fb /= T(2);  // Illinois: the other end stayed twice
        side = -1;
      } else {
        b = c;
        fb = fc;
        out = cur;
        if (side > 0) fa /= T(2);
        side = 1;
      }
    }
    locate_calls_ += rhs_.calls() - calls0;
    return result ? result : out;
  }

  // Applies firing_ at the current point (the discontinuity layer). Returns
  // the first stopping event or -1.
  int fire() {
    discontinuity::FireAt<T> at;
    at.kernel = &rhs_.kernel();
    at.t_log = at.t_eval = t_;
    at.x = x_.data();
    at.modes = rhs_.modes_data();
    at.params = rhs_.params().size() ? rhs_.params().data() : nullptr;
    const discontinuity::Fired fired = rhs_.layer().fire(
        rhs_.discrete(), std::span<const discontinuity::Firing>(firing_.data(), static_cast<std::size_t>(n_firing_)),
        at);
    if (fired.assigned) {
      sync_state();
      have_f_ = false;  // new state or modes: f and the signs afresh
    }
    return fired.stop_event;
  }

  // One accepted step, |h| <= bound, then the events. `lands`: the step was
  // clipped to exactly bound (and ends at *target, if given).
  StepResult<T> advance(int direction, T bound, const T* target, bool& lands) {
    lands = false;
    StepResult<T> out;
    out.t = t_;
    auto fail = [&](IntegratorStatus s) {
      stage_modes_.restore(rhs_);
      out.status = s;
      out.h = T(0);
      out.t = t_;
      return out;
    };
    if (direction != direction_) {
      direction_ = direction;
      invalidate();
      dt_ = T(0);
    }
    if (!have_f_) {
      const IntegratorStatus st = start_point();
      if (st != IntegratorStatus::Success) return fail(st);
    }
    const T dir = T(direction);
    if (dt_ == T(0)) dt_ = dir * first_step(bound);
    T h = dt_;
    if (options_.max_step > T(0) && math::fabs(h) > options_.max_step) h = dir * options_.max_step;
    bool clipped = false;
    if (math::fabs(h) >= bound) {
      h = dir * bound;
      clipped = true;
    }
    Slot& end = slots_[0];
    for (int fails = 0;; ++fails) {
      const IntegratorStatus too_small =
          norm_->last_nonfinite ? IntegratorStatus::NonFinite : IntegratorStatus::StepTooSmall;
      if (!math::isfinite(t_ + h)) return fail(IntegratorStatus::NonFinite);
      if (fails >= kMaxRejections || !(math::fabs(h) > T(0)) || t_ + h == t_) return fail(too_small);
      T next = h;
      if (try_step(next, end)) {
        // integrate_times: a step clipped short keeps the controller's.
        if (math::fabs(next) > math::fabs(dt_)) dt_ = next;
        break;
      }
      ++total_rejected_;
      dt_ = h = next;  // odeint's reduced step
      clipped = false;
    }
    lands = clipped;
    const T t_new = clipped && target ? *target : t_ + h;
    if (method_ == OdeintMethod::fehlberg78) eval(t_new, end.x.data(), end.f.data());
    for (std::size_t i = 0; i < end.x.size(); ++i)
      if (!math::isfinite(end.x[i]) || !math::isfinite(end.f[i])) return fail(IntegratorStatus::NonFinite);
    end.s = h;
    read_events(end.g);
    last_evaluated_ = &end;
    ++total_steps_;

    // Terminal events located on the step: the earliest root wins.
    Slot* cut = &end;
    int located = -1;
    for (int j = 0; options_.locate_stop_events && j < n_ev_; ++j) {
      if (!rhs_.layer().event(j).stops || crossing(j, cut->g[static_cast<std::size_t>(j)]) == 0) continue;
      located = j;
      cut = locate(j, cut);
    }
    // What fires at the cut: what has crossed there, and the located event
    // (its cut may be within rounding of the root on the near side).
    // The stages' modes were their own: the point's are the step's until an
    // event assigns them (f there afresh if it was evaluated with others).
    if (stage_modes_.restore(rhs_)) have_f_ = false;
    n_firing_ = 0;
    const bool at_end_cut = cut == &end;
    bool end_motion = false;  // the order-1 evaluation at the end, once
    for (int j = 0; j < n_ev_; ++j) {
      const std::size_t k = static_cast<std::size_t>(j);
      int c = crossing(j, cut->g[k]);
      if (j == located && c == 0) c = discontinuity::Layer<T>::time_crossing(sig_[k], direction_);
      // A mode-only event whose root a stage of the step crossed fires with
      // the step even if the end is back on its side: its modes held at that
      // stage (stage_modes), so they are latched. Without this, a reversal
      // whose new bank pushes its function back (a sliding surface) is never
      // fired, and dopri5's estimate, which sees the jump of f at every
      // step, crawls along the surface (HORUS with wind at 1e-10: 10^6 steps
      // of 5e-8 s after the root). Only while the function at the end, with
      // the step's modes, still moves towards the crossing: a stage state is
      // not on the solution (rkf78's stage 12, at the step start, can dip
      // below a function on zero there) and one that alone is past a root the
      // solution moves away from fires nothing. The record keeps only the
      // crossings fired this way.
      const int stage_crossing = stage_modes_.crossed_in_attempt(j);
      bool latched = c == 0 && at_end_cut && stage_crossing != 0;
      if (latched) {
        if (!end_motion) {
          rhs_.eval_selected(t_new, end.x.data(), f1_.data(), 1);
          last_evaluated_ = &end;
          end_motion = true;
        }
        const T motion = rhs_.derivative(info().events[k].var);
        latched = sign_of(motion) == stage_crossing;
      }
      if (latched) c = stage_crossing;
      else stage_modes_.forget_crossing(j);
      if (c != 0) firing_[static_cast<std::size_t>(n_firing_++)] = discontinuity::Firing{rhs_.n_switches() + j, c, 0};
    }
    // Move to the cut; the signs from the values there (an exact zero after
    // a crossing takes the sign after it).
    const bool at_end = cut == &end;
    const bool tape_at_cut = last_evaluated_ == cut;
    if (!at_end) lands = false;
    t_ = at_end ? t_new : t_ + cut->s;
    x_.swap(cut->x);
    f_.swap(cut->f);
    g0_.swap(cut->g);
    for (int j = 0; j < n_ev_; ++j) {
      const std::size_t k = static_cast<std::size_t>(j);
      // Fired on a stage's crossing: the sign after it, whatever the end's
      // value (else the end's later crossing would fire it a second time).
      if (stage_modes_.crossed_in_attempt(j) != 0 || g0_[k] == T(0)) sig_[k] = -sig_[k];
      else sig_[k] = sign_of(g0_[k]);
    }
    sync_state();
    out.h = cut->s;
    out.t = t_;
    if (n_firing_ == 0) return out;
    if (!tape_at_cut) {
      // The branches/segments and tape of the cut for the actions' values.
      const std::int64_t calls0 = rhs_.calls();
      rhs_.eval_selected(t_, x_.data(), f_.data());
      locate_calls_ += rhs_.calls() - calls0;
    }
    const int stop = fire();
    out.n_events = n_firing_;
    if (stop >= 0) {
      out.status = IntegratorStatus::Stopped;
      out.stop_event = stop;
    }
    return out;
  }

  // integrate_times over `times` (times[0] the start), every time observed.
  template <class Stepper>
  std::size_t integrate_times(const std::vector<T>& times, T dt,
                              const std::function<void(const state_type&, T)>& observer, state_type& x) {
    namespace ode = boost::numeric::odeint;
    Controlled<Stepper> stepper{typename Controlled<Stepper>::error_checker_type(norm_),
                                ode::default_step_adjuster<T, T>(options_.max_step)};
    return ode::integrate_times(boost::ref(stepper), System{this}, x, times.begin(), times.end(), dt, observer);
  }

  // propagate_grid without events: integrate_times from times[0].
  void run(const std::vector<T>& times, const std::function<void(const state_type&, T)>& observe, RkResult<T>& r) {
    const std::int64_t calls0 = rhs_.calls();
    const T t0 = times.front(), t1 = times.back();
    direction_ = t1 < t0 ? -1 : 1;
    if (!(options_.initial_step > T(0))) rhs_.eval_selected(t0, x_.data(), f_.data());
    T dt = first_step(math::fabs(t1 - t0));
    if (options_.max_step > T(0) && dt > options_.max_step) dt = options_.max_step;
    dt = direction_ > 0 ? dt : -dt;
    const std::int64_t calls_start = rhs_.calls();
    auto observer = [&](const state_type& x, T t) {
      for (int i = 0; i < n_; ++i)
        if (!math::isfinite(x[static_cast<std::size_t>(i)])) throw odeint_detail::NonFiniteState{};
      observe(x, t);
    };
    namespace ode = boost::numeric::odeint;
    std::size_t n_steps = 0;
    state_type x = x_;
    try {
      n_steps = method_ == OdeintMethod::dopri5 ? integrate_times<Dopri5>(times, dt, observer, x)
                                                : integrate_times<Rkf78>(times, dt, observer, x);
      r.status = IntegratorStatus::Success;
      x_ = x;
      t_ = t1;
    } catch (const odeint_detail::NonFiniteState&) {
      r.status = IntegratorStatus::NonFinite;
    } catch (const ode::step_adjustment_error&) {
      r.status = norm_->last_nonfinite ? IntegratorStatus::NonFinite : IntegratorStatus::StepTooSmall;
    } catch (const ode::no_progress_error&) {
      r.status = IntegratorStatus::MaxSteps;
    }
    sync_state();
    have_f_ = false;
    dt_ = T(0);
    r.t = t_;
    r.n_steps = static_cast<std::int64_t>(n_steps);
    r.n_rhs = rhs_.calls() - calls0;
    const std::int64_t stepping = rhs_.calls() - calls_start;
    const std::int64_t attempts = method_ == OdeintMethod::dopri5 ? (stepping - 1) / 6 : stepping / 13;
    r.n_rejected = r.status == IntegratorStatus::Success && attempts > r.n_steps ? attempts - r.n_steps : 0;
    total_steps_ += r.n_steps;
    total_rejected_ += r.n_rejected;
  }

  KernelRhs<T> rhs_;
  OdeintMethod method_;
  OdeintOptions<T> options_;
  int n_ = 0;
  int n_ev_ = 0;
  StageModes<T> stage_modes_;  // mode-only events per stage (options_.stage_modes)
  std::shared_ptr<odeint_detail::NormData<T>> norm_;
  Controlled<Dopri5> dopri5_;
  Controlled<Rkf78> rkf78_;

  T t_ = T(0);
  state_type x_, f_;           // the current point and f there (valid: have_f_)
  state_type y_, f1_, scale_;  // starting-step scratch
  Vector<T> state_;            // x_ as state() returns it
  Slot slots_[3];              // 0: the accepted step's end; 1, 2: samples
  const Slot* last_evaluated_ = nullptr;
  bool have_f_ = false;
  int direction_ = 0;
  T dt_ = T(0);  // odeint's step (signed); 0: estimate one

  std::vector<T> g0_;                          // event functions at the current point
  std::vector<int> sig_;                       // their signs there (0: unknown)
  std::vector<discontinuity::Firing> firing_;  // what fires at the cut
  int n_firing_ = 0;

  std::int64_t total_steps_ = 0, total_rejected_ = 0, locate_calls_ = 0;
};

}  // namespace taylorc::rk

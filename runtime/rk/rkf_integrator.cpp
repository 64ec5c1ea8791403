#include "runtime/rk/rkf_integrator.hpp"

#include <stdexcept>
#include <string>
#include <utility>

#include "runtime/integrator/grid.hpp"
#include "runtime/rk/rk_scalar.hpp"
#include "runtime/rk/rkf56_stages.hpp"
#include "runtime/rk/starting_step.hpp"

namespace taylorc::rk {

namespace {

using detail::abs_value;
using detail::max_of;
using detail::min_of;

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("RkfIntegrator: " + what);
}

template <class T>
Vector<T> expand_tolerance(const Vector<T>& given, T scalar, int n, const char* name) {
  if (given.size() == 0) return Vector<T>::Constant(n, scalar);
  require(given.size() == n, std::string(name) + " must have one entry per state");
  return given;
}

}  // namespace

template <class T>
RkfIntegrator<T>::RkfIntegrator(const Kernel<T>& kernel, RkOptions<T> options)
    : rhs_(kernel, "RkfIntegrator", options.log), options_(std::move(options)) {
  const KernelInfo& info = kernel.info();
  n_ = info.n_states;
  n_sw_ = rhs_.n_switches();
  n_ev_ = static_cast<int>(info.events.size());
  const RkOptions<T>& o = options_;
  require(o.safety > T(0) && o.safety <= T(1), "safety must be in (0, 1]");
  require(o.max_growth >= T(1) && math::isfinite(o.max_growth), "max_growth must be >= 1");
  require(o.max_shrink > T(0) && o.max_shrink <= T(1), "max_shrink must be in (0, 1]");
  require(o.max_iterations >= 1, "max_iterations must be >= 1");
  require(o.max_steps >= 0 && o.max_events >= 0 && o.zeno_steps >= 0, "counts must be >= 0");
  for (T v : {o.initial_step, o.max_step, o.min_step, o.zeno_step})
    require(math::isfinite(v) && v >= T(0), "step bounds must be finite and >= 0");

  abs_tol_ = expand_tolerance(o.abs_tol, o.tol_abs, n_, "abs_tol");
  rel_tol_ = expand_tolerance(o.rel_tol, o.tol_rel, n_, "rel_tol");
  abs_min_ = math::infinity<T>();
  rel_min_ = math::infinity<T>();
  for (int i = 0; i < n_; ++i) {
    require(math::isfinite(abs_tol_[i]) && abs_tol_[i] > T(0), "absolute tolerances must be > 0");
    require(math::isfinite(rel_tol_[i]) && rel_tol_[i] >= T(0), "relative tolerances must be >= 0");
    abs_min_ = min_of(abs_min_, abs_tol_[i]);
    if (rel_tol_[i] > T(0)) rel_min_ = min_of(rel_min_, rel_tol_[i]);
  }
  if (!(rel_min_ < math::infinity<T>())) rel_min_ = T(0);

  state_ = Vector<T>::Zero(n_);
  state_lo_ = Vector<T>::Zero(n_);
  k1_ = Vector<T>::Zero(n_);
  k_.assign(static_cast<std::size_t>(7 * n_), T(0));
  y_ = Vector<T>::Zero(n_);
  scale_ = Vector<T>::Zero(n_);
  err_ = Vector<T>::Zero(n_);
  require(!o.fixed_step || o.initial_step > T(0), "fixed_step needs initial_step > 0");
  for (Slot& s : slots_) {
    s.x = Vector<T>::Zero(n_);
    s.x_lo = Vector<T>::Zero(n_);
    s.f = Vector<T>::Zero(n_);
    s.g.assign(static_cast<std::size_t>(n_fn()), T(0));
  }
  g0_.assign(static_cast<std::size_t>(n_fn()), T(0));
  sig_.assign(static_cast<std::size_t>(n_ev_), 0);
  hair_held_.assign(static_cast<std::size_t>(n_ev_), 0);
  hair_.assign(static_cast<std::size_t>(n_fn()), T(0));
  fired_point_.assign(static_cast<std::size_t>(n_sw_), T(0));
  sw_held_.assign(static_cast<std::size_t>(n_sw_), 0);
  just_fired_.assign(static_cast<std::size_t>(n_fn()), 0);
  at_bound_.assign(static_cast<std::size_t>(n_fn()), 0);
  candidate_.assign(static_cast<std::size_t>(n_fn()), 0);
  cand_side_.assign(static_cast<std::size_t>(n_fn()), 0);
  firing_.assign(static_cast<std::size_t>(n_fn()), discontinuity::Firing{});
  zeno_ = discontinuity::ZenoRule<T>{o.zeno_steps, o.zeno_step};
  // Without G-stop, an event that only assigns modes (and records) sets
  // them at every stage whose state has crossed (stage_modes).
  stage_modes_ = StageModes<T>(info, !options_.gstop && options_.stage_modes && !options_.locate_events);
  f_end_ = Vector<T>::Zero(n_);
  keep_hermite_ = options_.grid == GridMode::hermite;
  if (keep_hermite_) {
    her_x0_ = Vector<T>::Zero(n_);
    her_f0_ = Vector<T>::Zero(n_);
    her_x1_ = Vector<T>::Zero(n_);
    her_f1_ = Vector<T>::Zero(n_);
  }
  kernel.initial_state(rhs_.params().size() ? rhs_.params().data() : nullptr, state_.data());
}

// ---------------------------------------------------------------- setters

template <class T>
void RkfIntegrator<T>::invalidate() {
  have_k1_ = false;
  fresh_ = true;
  have_hermite_ = false;
  rhs_.discrete().zeno_run = 0;
  for (char& c : just_fired_) c = 0;
  for (char& c : hair_held_) c = 0;
  for (char& c : sw_held_) c = 0;
  stage_modes_.begin_attempt();
}

template <class T>
void RkfIntegrator<T>::set_time(T t) {
  time_ = ExtendedTime<T>(t);
  invalidate();
  h_next_ = T(0);
}

template <class T>
void RkfIntegrator<T>::set_state(const Vector<T>& x) {
  require(x.size() == n_, "state size differs from the kernel's n_states");
  for (int i = 0; i < n_; ++i) state_[i] = x[i];
  state_lo_.setZero();
  invalidate();
  h_next_ = T(0);
}

template <class T>
void RkfIntegrator<T>::set_params(const Vector<T>& p) {
  rhs_.set_params(p.data(), p.size());
  invalidate();
}

template <class T>
void RkfIntegrator<T>::set_params(const std::vector<T>& p) {
  rhs_.set_params(p.data(), static_cast<Eigen::Index>(p.size()));
  invalidate();
}

template <class T>
void RkfIntegrator<T>::set_modes(const Vector<T>& m) {
  rhs_.set_modes(m.data(), m.size());
  invalidate();
}

template <class T>
void RkfIntegrator<T>::set_modes(const std::vector<T>& m) {
  rhs_.set_modes(m.data(), static_cast<Eigen::Index>(m.size()));
  invalidate();
}

template <class T>
void RkfIntegrator<T>::set_table(int i, std::shared_ptr<const tables::Table> table) {
  rhs_.set_table(i, std::move(table));
  invalidate();
}

template <class T>
void RkfIntegrator<T>::set_table(int i, tables::Table table) {
  set_table(i, std::make_shared<const tables::Table>(std::move(table)));
}

template <class T>
void RkfIntegrator<T>::set_table(const std::string& name, tables::Table table) {
  rhs_.set_table(name, std::make_shared<const tables::Table>(std::move(table)));
  invalidate();
}

template <class T>
std::string RkfIntegrator<T>::event_name(const EventRecord<T>& r) const {
  return rhs_.layer().name(r);
}

template <class T>
std::string RkfIntegrator<T>::outcome(IntegratorStatus status, int stop_event) const {
  return rhs_.layer().outcome(status, stop_event);
}

// ---------------------------------------------------------------- evaluation

template <class T>
int RkfIntegrator<T>::fn_var(int fn) const {
  return fn < n_sw_ ? rhs_.switch_set(fn).arg_var : info().events[static_cast<std::size_t>(fn - n_sw_)].var;
}

template <class T>
void RkfIntegrator<T>::eval(T t, const T* x, T* f, int order) {
  if (options_.gstop) {
    rhs_.eval_held(t, x, f, order);
    return;
  }
  // The modes that hold at this stage: those at the step start, changed by
  // the mode-assigning events whose functions have crossed here.
  stage_modes_.eval(rhs_, t, x, f, order, [this](int j, T g) { return event_crosses(j, g, direction_) ? 1 : 0; });
}

template <class T>
void RkfIntegrator<T>::read_values(std::vector<T>& g) const {
  for (int fn = 0; fn < n_fn(); ++fn) g[static_cast<std::size_t>(fn)] = rhs_.value(fn_var(fn));
}

template <class T>
IntegratorStatus RkfIntegrator<T>::start_point(int direction, bool after_event) {
  const T t = time_.value();
  const T* x = state_.data();
  T* k1 = k1_.data();
  // One order-1 call: f, and the motion of every argument and event
  // function (ties at a point, signs at a root).
  rhs_.eval_held(t, x, k1, 1);
  for (int pass = 0; pass <= n_sw_; ++pass) {
    bool changed = false;
    for (int i = 0; i < n_sw_; ++i) {
      const std::size_t k = static_cast<std::size_t>(i);
      const int var = rhs_.switch_set(i).arg_var;
      const T v = rhs_.value(var);
      const int motion = sign_of(rhs_.derivative(var) * T(direction));
      const int from = rhs_.switch_set(i).region;
      int to = rhs_.region_for(i, v, motion);
      if (after_event && sw_held_[k] && to != from) {
        // Switched at point p (at this time), the argument left within
        // rounding on the old side: the new region holds if the argument
        // moves into it; if it turned back (an event's action), the region
        // follows it.
        const T p = fired_point_[k];
        const int head = motion != 0 && p == p ? rhs_.region_for(i, p, motion) : from;
        if (head == from && abs_value(v - p) <= hair_[k]) to = from;
      }
      if (to == from) continue;
      rhs_.set_region(i, to);
      sw_held_[k] = 0;
      changed = true;
      if (after_event && options_.gstop) {
        // A switch after an event: a G-stop at the event time; crossing 0
        // for an argument that an assignment made jump (g0_ still holds the
        // values before the actions).
        const T before = g0_[k];
        const bool jumped = abs_value(v - before) > math::sqrt(math::epsilon<T>()) * max_of(T(1), abs_value(before));
        const int crossing = jumped ? 0 : (to > from ? 1 : -1) * direction;
        rhs_.layer().record_switch(rhs_.discrete(), i, from, crossing, time_.hi());
      }
    }
    if (!changed) break;
    rhs_.eval_held(t, x, k1, 1);
  }
  for (int i = 0; i < n_; ++i)
    if (!math::isfinite(k1[i]) || !math::isfinite(x[i])) return IntegratorStatus::NonFinite;
  read_values(g0_);
  stage_modes_.begin_step(rhs_);
  for (int j = 0; j < n_ev_; ++j) {
    const int fn = n_sw_ + j;
    const T g = g0_[static_cast<std::size_t>(fn)];
    const int motion = sign_of(rhs_.derivative(fn_var(fn)) * T(direction));
    int& sig = sig_[static_cast<std::size_t>(j)];
    char& held = hair_held_[static_cast<std::size_t>(j)];
    if (after_event && just_fired_[static_cast<std::size_t>(fn)] &&
        abs_value(g) <= hair_[static_cast<std::size_t>(fn)]) {
      // On the root just fired: the sign is that of the motion (else the
      // post-crossing sign fire() set), held while g stays within the hair.
      if (motion != 0) sig = motion;
      held = 1;
    } else if (held && abs_value(g) <= hair_[static_cast<std::size_t>(fn)]) {
      // Still on the root it fired on earlier (another event fired here).
    } else if (after_event && stage_modes_.keeps_sign_after(j, motion, sig)) {
      // Fired on a stage's crossing (do_step): the sign after it.
    } else {
      sig = g != T(0) ? sign_of(g) : motion;
      held = 0;
    }
  }
  stage_modes_.begin_attempt();
  have_k1_ = true;
  return IntegratorStatus::Success;
}

template <class T>
T RkfIntegrator<T>::initial_step(int direction, T bound) {
  if (options_.initial_step > T(0)) return options_.initial_step;
  return starting_step(n_, state_.data(), k1_.data(), scale_.data(), Rkf56::order, direction, bound, time_.value(),
                       y_.data(), k_.data(), [this](T t, const T* y, T* f) { eval(t, y, f); });
}

template <class T>
T RkfIntegrator<T>::attempt(T h, Slot& slot) {
  stage_modes_.begin_attempt();
  auto f = [this](T t, const T* y, T* k) { eval(t, y, k); };
  rkf56_stages(n_, time_, state_.data(), k1_.data(), k_.data(), y_.data(), h, true, f);
  const T err = rkf56_error(n_, k1_.data(), k_.data(), h, scale_.data(), err_.data());
  if (!(err <= math::max_value<T>())) return math::infinity<T>();
  const bool finite = rkf56_update(n_, state_.data(), state_lo_.data(), k1_.data(), k_.data(), h, options_.compensated,
                                   slot.x.data(), slot.x_lo.data());
  slot.s = h;
  return finite ? err : math::infinity<T>();
}

template <class T>
void RkfIntegrator<T>::trial(T s, Slot& slot) {
  auto f = [this](T t, const T* y, T* k) { eval(t, y, k); };
  rkf56_stages(n_, time_, state_.data(), k1_.data(), k_.data(), y_.data(), s, false, f);
  rkf56_update(n_, state_.data(), state_lo_.data(), k1_.data(), k_.data(), s, options_.compensated, slot.x.data(),
               slot.x_lo.data());
  slot.s = s;
  finish_slot(slot);
}

template <class T>
void RkfIntegrator<T>::finish_slot(Slot& slot, const T* t_exact) {
  // The time exactly as the step will leave it (commit(), or the target a
  // clipped step lands on), so that the functions' values here are the ones
  // the next step starts from.
  ExtendedTime<T> t_end = time_;
  t_end.add(slot.s);
  eval(t_exact ? *t_exact : t_end.value(), slot.x.data(), slot.f.data());
  read_values(slot.g);
}

template <class T>
void RkfIntegrator<T>::commit(Slot& slot) {
  // Stage modes (without G-stop) were the stages' own: the point's modes are
  // the step's until an event assigns them.
  stage_modes_.restore(rhs_);
  state_.swap(slot.x);
  state_lo_.swap(slot.x_lo);
  k1_.swap(slot.f);
  time_.add(slot.s);
  // The events' signs from the new values; an exact zero after a crossing
  // takes the sign after it.
  for (int j = 0; j < n_ev_; ++j) {
    const T g = slot.g[static_cast<std::size_t>(n_sw_ + j)];
    int& sig = sig_[static_cast<std::size_t>(j)];
    char& held = hair_held_[static_cast<std::size_t>(j)];
    if (held && abs_value(g) <= hair_[static_cast<std::size_t>(n_sw_ + j)]) continue;  // still on its root
    held = 0;
    if (g != T(0)) sig = sign_of(g);
    else if (sig != 0) sig = -sig;
  }
  g0_.swap(slot.g);
  // A switch held on its point is released once its argument is in its
  // region or clear of the point.
  for (int i = 0; i < n_sw_; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    if (!sw_held_[k]) continue;
    const T v = g0_[k];
    if (rhs_.region_for(i, v) == rhs_.switch_set(i).region || !(abs_value(v - fired_point_[k]) <= hair_[k]))
      sw_held_[k] = 0;
  }
  for (char& c : just_fired_) c = 0;
  ++total_steps_;
}

template <class T>
void RkfIntegrator<T>::store_hermite(const Slot& end) {
  if (!keep_hermite_) return;
  her_x0_ = state_;
  her_f0_ = k1_;
  her_x1_ = end.x;
  her_f1_ = end.f;
  her_t0_ = time_.value();
  her_h_ = end.s;
  have_hermite_ = true;
}

template <class T>
int RkfIntegrator<T>::fire(int direction) {
  // What this integrator keeps so as not to locate a root just fired again
  // (the layer does the rest): the point a switch leaves from, an event's
  // sign after its crossing.
  for (int c = 0; c < n_firing_; ++c) {
    const discontinuity::Firing& f = firing_[static_cast<std::size_t>(c)];
    const std::size_t k = static_cast<std::size_t>(f.fn);
    just_fired_[k] = 1;
    if (f.fn >= n_sw_) {
      sig_[static_cast<std::size_t>(f.fn - n_sw_)] = f.crossing * direction;
      continue;
    }
    const SwitchSet<T>& s = rhs_.switch_set(f.fn);
    const int from = s.region;
    if (f.to == from + 1) fired_point_[k] = s.points[static_cast<std::size_t>(from)];
    else if (f.to == from - 1) fired_point_[k] = s.points[static_cast<std::size_t>(f.to)];
    else fired_point_[k] = math::quiet_nan<T>();
    sw_held_[k] = 1;
  }
  discontinuity::FireAt<T> at;
  at.kernel = &rhs_.kernel();
  at.t_log = time_.hi();
  at.t_eval = time_.value();
  at.x = state_.data();
  at.x_lo = state_lo_.data();
  at.modes = rhs_.modes_data();
  at.params = rhs_.params().size() ? rhs_.params().data() : nullptr;
  const discontinuity::Fired fired = rhs_.layer().fire(
      rhs_.discrete(), std::span<const discontinuity::Firing>(firing_.data(), static_cast<std::size_t>(n_firing_)), at);
  have_k1_ = false;
  return fired.stop_event;
}

template <class T>
StepResult<T> RkfIntegrator<T>::after_firing(StepResult<T> out, int direction, bool cut) {
  const int stop = fire(direction);
  out.n_events = n_firing_;
  const IntegratorStatus st = start_point(direction, true);
  if (st != IntegratorStatus::Success) {
    out.status = st;
    out.h = T(0);
    out.t = time();
    return out;
  }
  if (stop >= 0) {
    out.status = IntegratorStatus::Stopped;
    out.stop_event = stop;
  } else if (cut && discontinuity::Layer<T>::note_step(rhs_.discrete(), zeno_, true, abs_value(out.h), time())) {
    out.status = IntegratorStatus::Zeno;
  }
  return out;
}

// ---------------------------------------------------------------- stepping

template <class T>
StepResult<T> RkfIntegrator<T>::do_step(int direction, T bound, bool& lands, const T* target) {
  lands = false;
  direction_ = direction;
  StepResult<T> out;
  out.t = time();
  if (direction != last_direction_) {
    last_direction_ = direction;
    invalidate();
    h_next_ = T(0);
  }
  auto fail = [&](IntegratorStatus s) {
    out.status = s;
    out.h = T(0);
    out.t = time();
    return out;
  };
  if (!have_k1_) {
    const bool was_fresh = fresh_;
    const IntegratorStatus st = start_point(direction, false);
    fresh_ = false;
    if (st != IntegratorStatus::Success) return fail(st);
    if (was_fresh && options_.gstop) {
      // A crossing exactly at the start: g = 0, moving in the event's
      // direction; fires with a zero-length step.
      n_firing_ = 0;
      for (int j = 0; j < n_ev_; ++j) {
        const int s = sig_[static_cast<std::size_t>(j)];
        if (g0_[static_cast<std::size_t>(n_sw_ + j)] != T(0) || s == 0) continue;
        const int crossing = s * direction;  // its motion's sign, in time
        if (!rhs_.layer().accepts(j, crossing)) continue;
        hair_[static_cast<std::size_t>(n_sw_ + j)] = T(0);
        firing_[static_cast<std::size_t>(n_firing_++)] = discontinuity::Firing{n_sw_ + j, crossing, 0};
      }
      if (n_firing_ > 0) {
        for (char& c : just_fired_) c = 0;
        return after_firing(out, direction, false);
      }
    }
  }

  for (int i = 0; i < n_; ++i) scale_[i] = max_of(rel_tol_[i] * abs_value(state_[i]), abs_tol_[i]);
  T h_abs = h_next_ > T(0) ? h_next_ : initial_step(direction, bound);
  if (options_.max_step > T(0) && h_abs > options_.max_step) h_abs = options_.max_step;
  const T natural = h_abs;
  bool clipped = false;
  if (h_abs >= bound) {
    h_abs = bound;
    clipped = true;
  }
  Slot* end = &slots_[0];
  const T t = time_.hi();
  bool rejected = false, nonfinite = false;
  T err;
  for (;;) {
    const T h = direction > 0 ? h_abs : -h_abs;
    if (!(h_abs > T(0)) || h_abs < options_.min_step || h_abs < math::min_normal<T>() || t + h == t)
      return fail(nonfinite ? IntegratorStatus::NonFinite : IntegratorStatus::StepTooSmall);
    if (!math::isfinite(t + h)) return fail(IntegratorStatus::NonFinite);
    err = attempt(h, *end);
    if (options_.fixed_step && err < math::infinity<T>()) err = T(0);  // no control: accept
    if (err <= T(1)) {
      finish_slot(*end, clipped ? target : nullptr);
      for (int i = 0; i < n_ && err <= T(1); ++i)
        if (!math::isfinite(end->f[i])) err = math::infinity<T>();
    }
    if (err <= T(1)) break;
    if (options_.fixed_step) return fail(IntegratorStatus::NonFinite);
    ++total_rejected_;
    rejected = true;
    clipped = false;
    nonfinite = !(err < math::infinity<T>());
    T fac = options_.max_shrink;
    if (!nonfinite) fac = max_of(options_.max_shrink, options_.safety * math::pow(err, T(-1) / T(Rkf56::order + 1)));
    h_abs *= fac;
  }
  // The next step: 0.9 E^(-1/6) within the bounds, no growth after a
  // rejection; a step clipped to the target keeps the controller's.
  T fac = err > T(0) ? options_.safety * math::pow(err, T(-1) / T(Rkf56::order + 1)) : options_.max_growth;
  fac = min_of(options_.max_growth, max_of(options_.max_shrink, fac));
  if (rejected && fac > T(1)) fac = T(1);
  T proposal = h_abs * fac;
  if (clipped && !rejected && natural > proposal) proposal = natural;
  h_next_ = options_.fixed_step ? options_.initial_step : proposal;

  // Crossings over the step.
  int primary = -1;
  bool end_fire = false;
  bool end_motion = false;  // the order-1 evaluation at the end, once
  for (int fn = 0; fn < n_fn(); ++fn) {
    at_bound_[static_cast<std::size_t>(fn)] = 0;
    bool c = crosses(fn, *end, direction);
    if (fn >= n_sw_) {
      // A mode-only event whose root a stage crossed (stage_modes) fires
      // with the step even if the end is back on its side, while the
      // function there still moves towards the crossing: its modes held at
      // that stage. Without this, a reversal whose new bank turns its
      // function back (a sliding surface) fires late or never
      // (tests/rk/test_events.cpp; OdeintIntegrator does the same).
      const int j = fn - n_sw_;
      bool latch = stage_modes_.crossed_in_attempt(j) != 0;
      if (!c && latch) {
        if (!end_motion) {
          ExtendedTime<T> t_end = time_;
          t_end.add(end->s);
          rhs_.eval_selected(t_end.value(), end->x.data(), f_end_.data(), 1);
          end_motion = true;
        }
        latch = sign_of(rhs_.derivative(fn_var(fn)) * T(direction)) == -sig_[static_cast<std::size_t>(j)];
      } else {
        latch = false;
      }
      if (!latch) stage_modes_.forget_crossing(j);
      c = c || latch;
    }
    candidate_[static_cast<std::size_t>(fn)] = c ? 1 : 0;
    cand_side_[static_cast<std::size_t>(fn)] = c && fn < n_sw_ ? crossing_side(fn, *end) : 0;
    if (!c) continue;
    if (locatable(fn)) primary = fn;
    else end_fire = true;
  }

  if (primary < 0) {
    store_hermite(*end);
    commit(*end);
    discontinuity::Layer<T>::note_step(rhs_.discrete(), zeno_, false, T(0), T(0));
    lands = clipped;
    if (lands && target) time_ = ExtendedTime<T>(*target);
    out.h = end->s;
    out.t = time();
    if (!end_fire) return out;
    // Without G-stop: events fire at the end of the step that crossed.
    n_firing_ = 0;
    for (int fn = n_sw_; fn < n_fn(); ++fn) {
      if (!candidate_[static_cast<std::size_t>(fn)]) continue;
      const int j = fn - n_sw_;
      hair_[static_cast<std::size_t>(fn)] = T(0);
      // The sign before the crossing was -(the sign at the end) (commit set
      // it); fired on a stage's crossing alone, the end is still on the
      // side before it: that sign, and the one after it from now on.
      int& sig = sig_[static_cast<std::size_t>(j)];
      if (stage_modes_.crossed_in_attempt(j)) sig = -sig;
      firing_[static_cast<std::size_t>(n_firing_++)] = discontinuity::Firing{fn, sig * direction, 0};
    }
    return after_firing(out, direction, false);
  }

  // Locate the earliest root: each function crossing before the current
  // bracket end is located in turn (the earliest estimate first); a root
  // found strictly earlier becomes the new end.
  Slot* cut_slot = end;
  int bound_fn = -1;
  const T h_full = end->s;  // `end` may serve as scratch once the bound moves
  const int guard = 4 * n_fn() + 4;
  for (int iter = 0; iter < guard; ++iter) {
    int pick = -1;
    T best = math::infinity<T>();
    for (int fn = 0; fn < n_fn(); ++fn) {
      const std::size_t k = static_cast<std::size_t>(fn);
      if (fn == bound_fn || at_bound_[k] || !locatable(fn) || !crosses(fn, *cut_slot, direction)) continue;
      const T e = estimate(fn, *cut_slot);
      if (e < best || pick < 0) {
        best = e;
        pick = fn;
      }
    }
    if (pick < 0) break;
    if (pick < n_sw_) cand_side_[static_cast<std::size_t>(pick)] = crossing_side(pick, *cut_slot);
    const Located loc = locate(pick, cut_slot);
    if (loc.at_start) {
      // A root at the step start: switch / fire there, no step (what fired
      // at this point before stays marked). For an event that just fired
      // here this means its function went straight back across its root
      // against the motion it started with (a ball at rest on the ground):
      // it fires again, and a run of such zero-length steps is Zeno.
      n_firing_ = 0;
      if (pick < n_sw_) {
        const int side = crossing_side(pick, *cut_slot);
        const int to = rhs_.region_for(pick, g0_[static_cast<std::size_t>(pick)], side);
        firing_[static_cast<std::size_t>(n_firing_++)] = discontinuity::Firing{pick, side * direction, to};
      } else {
        const int j = pick - n_sw_;
        hair_[static_cast<std::size_t>(pick)] = g_tolerance(pick, T(0), g0_[static_cast<std::size_t>(pick)], T(0));
        firing_[static_cast<std::size_t>(n_firing_++)] = discontinuity::Firing{
            pick, discontinuity::Layer<T>::time_crossing(sig_[static_cast<std::size_t>(j)], direction), 0};
      }
      out.h = T(0);
      return after_firing(out, direction, true);
    }
    // A root at the same cut, to the time resolution (e.g. two tables of
    // one argument with the same knot): fires with it.
    const T same = T(16) * math::epsilon<T>() * (abs_value(time_.hi()) + abs_value(cut_slot->s));
    if (bound_fn >= 0 && (loc.slot == cut_slot || abs_value(loc.slot->s - cut_slot->s) <= same)) {
      at_bound_[static_cast<std::size_t>(pick)] = 1;
      continue;
    }
    cut_slot = loc.slot;
    bound_fn = pick;
    for (char& c : at_bound_) c = 0;
  }

  if (bound_fn < 0) {
    // Nothing crossed after all (cannot happen: a candidate is located or
    // fires at the start); the step stands as it is.
    store_hermite(*end);
    commit(*end);
    discontinuity::Layer<T>::note_step(rhs_.discrete(), zeno_, false, T(0), T(0));
    lands = clipped;
    if (lands && target) time_ = ExtendedTime<T>(*target);
    out.h = end->s;
    out.t = time();
    return out;
  }

  // The cut: the located function, the others with a root at the same
  // place (crossed there, or crossing over the step and within their
  // tolerance of zero there).
  Slot& cut = *cut_slot;
  n_firing_ = 0;
  for (int fn = 0; fn < n_fn(); ++fn) {
    const std::size_t k = static_cast<std::size_t>(fn);
    const bool shows = crosses(fn, cut, direction);
    bool fires = fn == bound_fn || at_bound_[k] || shows;
    // Side of a switch's crossing: from the cut if it shows there, else from
    // the full step.
    const int side = fn < n_sw_ ? (shows ? crossing_side(fn, cut) : cand_side_[k]) : 0;
    if (!fires && candidate_[k]) {
      // A root within rounding of the cut in time (16 eps (|t| + |s|), the
      // distance from the secant slope) fires with it; a later one, even
      // within the location tolerance, is found by the next step.
      const T p = crossed_point(fn, side);
      const T g = cut.g[k] - p;
      const T slope = (g - (g0_[k] - p)) / cut.s;
      const T dt = abs_value(g / slope);
      fires = dt <= T(16) * math::epsilon<T>() * (abs_value(time_.hi()) + abs_value(cut.s));
    }
    if (!fires) continue;
    if (fn < n_sw_) {
      if (side == 0) continue;
      const T p = crossed_point(fn, side);
      const T floor = T(8) * math::epsilon<T>() * max_of(abs_value(p), abs_value(cut.g[k]));
      hair_[k] = T(2) * max_of(max_of(g_tolerance(fn, p, g0_[k] - p, cut.g[k] - p), abs_value(cut.g[k] - p)), floor);
      firing_[static_cast<std::size_t>(n_firing_++)] =
          discontinuity::Firing{fn, side * direction, rhs_.switch_set(fn).region + side};
    } else {
      const int j = fn - n_sw_;
      const T g = cut.g[k];
      const T floor = T(8) * math::epsilon<T>() * abs_value(g0_[k]);
      hair_[k] = T(2) * max_of(max_of(g_tolerance(fn, T(0), g0_[k], g), abs_value(g)), floor);
      firing_[static_cast<std::size_t>(n_firing_++)] = discontinuity::Firing{
          fn, discontinuity::Layer<T>::time_crossing(sig_[static_cast<std::size_t>(j)], direction), 0};
    }
  }
  // commit() sets every event's sign from the cut's values; fire() then
  // gives the firing ones their sign after the crossing.
  store_hermite(cut);
  const bool at_end = cut.s == h_full;
  commit(cut);
  lands = clipped && at_end;
  if (lands && target) time_ = ExtendedTime<T>(*target);  // events at the target are logged there
  out.h = cut.s;
  out.t = time();
  return after_firing(out, direction, true);
}

template <class T>
StepResult<T> RkfIntegrator<T>::step(T max_h) {
  if (!(max_h == max_h) || max_h == T(0)) return {IntegratorStatus::InvalidInput, T(0), time()};
  rhs_.require_tables();
  bool lands = false;
  return do_step(max_h > T(0) ? 1 : -1, abs_value(max_h), lands, nullptr);
}

template <class T>
template <class AfterStep>
RkResult<T> RkfIntegrator<T>::propagate(T t_end, AfterStep&& after_step) {
  rhs_.require_tables();
  RkResult<T> r;
  r.t = time();
  if (!math::isfinite(t_end)) {
    r.status = IntegratorStatus::InvalidInput;
    return r;
  }
  const std::int64_t rhs0 = rhs_.calls(), rej0 = total_rejected_, loc0 = locate_calls_;
  const int direction = time_.distance_to(t_end) < T(0) ? -1 : 1;
  r.min_h = math::infinity<T>();
  for (;;) {
    const T remaining = abs_value(time_.distance_to(t_end));
    if (remaining == T(0)) {
      time_ = ExtendedTime<T>(t_end);
      break;
    }
    if (options_.max_steps != 0 && r.n_steps >= options_.max_steps) {
      r.status = IntegratorStatus::MaxSteps;
      break;
    }
    bool lands = false;
    const StepResult<T> s = do_step(direction, remaining, lands, &t_end);
    const bool taken = s.h != T(0) || s.n_events > 0;
    if (taken) {
      if (lands) time_ = ExtendedTime<T>(t_end);
      discontinuity::count_step(r, s);
      after_step();
    }
    if (!discontinuity::continues(r, s, options_.max_events)) break;
    if (lands) break;
  }
  if (r.n_steps == 0) r.min_h = T(0);
  r.t = time();
  r.n_rhs = rhs_.calls() - rhs0;
  r.n_rejected = total_rejected_ - rej0;
  r.n_locate_rhs = locate_calls_ - loc0;
  return r;
}

template <class T>
RkResult<T> RkfIntegrator<T>::propagate_until(T t_end) {
  return propagate(t_end, [] {});
}

template <class T>
RkGridResult<T> RkfIntegrator<T>::propagate_grid(const std::vector<T>& grid) {
  RkGridResult<T> out;
  out.t = time();
  const std::size_t n_points = grid.size();
  const int direction = grid_direction(grid, [this](T t) { return time_.distance_to(t); });
  if (direction == 0) {
    out.status = IntegratorStatus::InvalidInput;
    return out;
  }
  out.states.resize(static_cast<Eigen::Index>(n_points), n_);
  std::size_t next = 0;
  auto fill_reached = [&] {
    while (next < n_points) {
      const T ahead = T(direction) * time_.distance_to(grid[next]);
      if (ahead > T(0)) break;
      T* row = out.states.row(static_cast<Eigen::Index>(next)).data();
      if (ahead == T(0) || !have_hermite_) {
        for (int i = 0; i < n_; ++i) row[i] = state_[i];
      } else {
        // Cubic Hermite on the last step.
        const T th = (grid[next] - her_t0_) / her_h_;
        const T t2 = th * th, t3 = t2 * th;
        const T h00 = T(2) * t3 - T(3) * t2 + T(1), h10 = t3 - T(2) * t2 + th;
        const T h01 = T(3) * t2 - T(2) * t3, h11 = t3 - t2;
        for (int i = 0; i < n_; ++i)
          row[i] = h00 * her_x0_[i] + h10 * her_h_ * her_f0_[i] + h01 * her_x1_[i] + h11 * her_h_ * her_f1_[i];
      }
      ++next;
    }
  };
  fill_reached();
  if (options_.grid == GridMode::hermite) {
    accumulate<T>(out, propagate(grid.back(), fill_reached));
  } else {
    have_hermite_ = false;
    while (next < n_points) {
      const RkResult<T> r = propagate(grid[next], [] {});
      accumulate<T>(out, r);
      if (r.status != IntegratorStatus::Success) break;
      fill_reached();
    }
  }
  out.states.conservativeResize(static_cast<Eigen::Index>(next), n_);
  return out;
}

template class RkfIntegrator<double>;
template class RkfIntegrator<long double>;
#ifdef TAYLORC_HAS_FLOAT128
template class RkfIntegrator<__float128>;
#endif

}  // namespace taylorc::rk

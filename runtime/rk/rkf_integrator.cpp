#include "runtime/rk/rkf_integrator.hpp"

#include <stdexcept>
#include <string>
#include <utility>

#include "runtime/events/event_actions.hpp"
#include "runtime/integrator/grid.hpp"
#include "runtime/rk/rkf56_tableau.hpp"
#include "runtime/rk/starting_step.hpp"

namespace taylorc::rk {

namespace {

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("RkfIntegrator: " + what);
}

template <class T>
Vector<T> expand_tolerance(const Vector<T>& given, T scalar, int n, const char* name) {
  if (given.size() == 0) return Vector<T>::Constant(n, scalar);
  require(given.size() == n, std::string(name) + " must have one entry per state");
  return given;
}

template <class T>
T abs_value(T x) {
  return math::fabs(x);
}

template <class T>
T max_of(T a, T b) {
  return a > b ? a : b;
}

template <class T>
T min_of(T a, T b) {
  return a < b ? a : b;
}

// Root nearest x2 of the parabola through the three samples (Muller's
// step, paper Eq. 62-65); NaN/inf when the parabola degenerates or has no
// real root (near an extremum of g its vertex is no root: the caller falls
// back to bisection).
template <class T>
T muller_step(T x0, T f0, T x1, T f1, T x2, T f2) {
  const T h1 = x1 - x0, h2 = x2 - x1;
  const T d1 = (f1 - f0) / h1, d2 = (f2 - f1) / h2;
  const T a = (d2 - d1) / (h1 + h2);
  const T b = a * h2 + d2;
  const T disc = b * b - T(4) * a * f2;
  if (disc < T(0)) return math::quiet_nan<T>();
  const T rad = math::sqrt(disc);
  const T den = abs_value(b + rad) >= abs_value(b - rad) ? b + rad : b - rad;
  return x2 - T(2) * f2 / den;
}

// Strictly between a and b (either order).
template <class T>
bool strictly_between(T x, T a, T b) {
  return (x - a) * (x - b) < T(0);
}

// The tableau as constants of T (exact to T's precision).
template <class T>
struct Coef {
  static constexpr T c2 = value_of<T>(Rkf56::c[1]);
  static constexpr T c3 = value_of<T>(Rkf56::c[2]);
  static constexpr T c4 = value_of<T>(Rkf56::c[3]);
  static constexpr T c5 = value_of<T>(Rkf56::c[4]);
  static constexpr T a21 = value_of<T>(Rkf56::a[1][0]);
  static constexpr T a31 = value_of<T>(Rkf56::a[2][0]);
  static constexpr T a32 = value_of<T>(Rkf56::a[2][1]);
  static constexpr T a41 = value_of<T>(Rkf56::a[3][0]);
  static constexpr T a42 = value_of<T>(Rkf56::a[3][1]);
  static constexpr T a43 = value_of<T>(Rkf56::a[3][2]);
  static constexpr T a51 = value_of<T>(Rkf56::a[4][0]);
  static constexpr T a52 = value_of<T>(Rkf56::a[4][1]);
  static constexpr T a53 = value_of<T>(Rkf56::a[4][2]);
  static constexpr T a54 = value_of<T>(Rkf56::a[4][3]);
  static constexpr T a61 = value_of<T>(Rkf56::a[5][0]);
  static constexpr T a62 = value_of<T>(Rkf56::a[5][1]);
  static constexpr T a63 = value_of<T>(Rkf56::a[5][2]);
  static constexpr T a64 = value_of<T>(Rkf56::a[5][3]);
  static constexpr T a65 = value_of<T>(Rkf56::a[5][4]);
  static constexpr T a71 = value_of<T>(Rkf56::a[6][0]);
  static constexpr T a73 = value_of<T>(Rkf56::a[6][2]);
  static constexpr T a74 = value_of<T>(Rkf56::a[6][3]);
  static constexpr T a75 = value_of<T>(Rkf56::a[6][4]);
  static constexpr T a81 = value_of<T>(Rkf56::a[7][0]);
  static constexpr T a82 = value_of<T>(Rkf56::a[7][1]);
  static constexpr T a83 = value_of<T>(Rkf56::a[7][2]);
  static constexpr T a84 = value_of<T>(Rkf56::a[7][3]);
  static constexpr T a85 = value_of<T>(Rkf56::a[7][4]);
  static constexpr T a87 = value_of<T>(Rkf56::a[7][6]);
  static constexpr T b1 = value_of<T>(Rkf56::b[0]);
  static constexpr T b3 = value_of<T>(Rkf56::b[2]);
  static constexpr T b4 = value_of<T>(Rkf56::b[3]);
  static constexpr T b5 = value_of<T>(Rkf56::b[4]);
  static constexpr T b6 = value_of<T>(Rkf56::b[5]);
  // bhat - b = e (-1, 0, 0, 0, 0, -1, 1, 1)
  static constexpr T e = value_of<T>(Rkf56::bhat[6]);
};

// The zero-valued entries the stage formulas skip, checked once here.
static_assert(Rkf56::a[6][1].num == 0 && Rkf56::a[6][5].num == 0 && Rkf56::a[7][5].num == 0);
static_assert(Rkf56::b[1].num == 0 && Rkf56::b[6].num == 0 && Rkf56::b[7].num == 0);
static_assert(Rkf56::c[6].num == 0 && Rkf56::c[5].num == 1 && Rkf56::c[5].den == 1 && Rkf56::c[7].num == 1 &&
              Rkf56::c[7].den == 1);

}  // namespace

template <class T>
RkfIntegrator<T>::RkfIntegrator(const Kernel<T>& kernel, RkOptions<T> options)
    : rhs_(kernel), options_(std::move(options)) {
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
  firing_.assign(static_cast<std::size_t>(n_fn()), Firing{});
  check_event_actions(info, "RkfIntegrator");
  for (const EventInfo& e : info.events) {
    const bool stops = event_stops(e);
    ev_dir_.push_back(e.direction);
    ev_stops_.push_back(stops ? 1 : 0);
    ev_assigns_.push_back(event_assigns(e) ? 1 : 0);
  }
  values_.assign(static_cast<std::size_t>(info.n_action_values), T(0));
  // Without G-stop, an event that only assigns modes (and records) sets
  // them at every stage whose state has crossed (stage_modes).
  stage_modes_ = StageModes<T>(info, !options_.gstop && options_.stage_modes && !options_.locate_events);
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
  tiny_run_ = 0;
  for (char& c : just_fired_) c = 0;
  for (char& c : hair_held_) c = 0;
  for (char& c : sw_held_) c = 0;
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
void RkfIntegrator<T>::require_tables() const {
  const int i = rhs_.missing_table();
  if (i >= 0)
    throw std::logic_error("RkfIntegrator: table '" + info().tables[static_cast<std::size_t>(i)].name +
                           "' has no data (set_table)");
}

template <class T>
std::string RkfIntegrator<T>::event_name(const EventRecord<T>& r) const {
  return event_record_name(info(), r);
}

template <class T>
std::string RkfIntegrator<T>::outcome(IntegratorStatus status, int stop_event) const {
  return event_outcome(info(), status, stop_event);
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
  stage_modes_.eval(rhs_, t, x, f, order, [this](int j, T g) { return event_crosses(j, g, direction_); });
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
        const SwitchSet<T>& s = rhs_.switch_set(i);
        const T before = g0_[k];
        const bool jumped = abs_value(v - before) > math::sqrt(math::epsilon<T>()) * max_of(T(1), abs_value(before));
        const int crossing = jumped ? 0 : (to > from ? 1 : -1) * direction;
        ++counts_[static_cast<std::size_t>(s.kind)];
        if (options_.log)
          log_.push_back(
              EventRecord<T>{time_.hi(), s.kind, s.index, crossing, rhs_.log_value(i, from), rhs_.log_value(i, to)});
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
    } else {
      sig = g != T(0) ? sign_of(g) : motion;
      held = 0;
    }
  }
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
  using C = Coef<T>;
  const int n = n_;
  const T t = time_.hi(), tl = time_.lo();
  const T* x = state_.data();
  const T* k1 = k1_.data();
  T* k2 = k_.data();
  T* k3 = k2 + n;
  T* k4 = k3 + n;
  T* k5 = k4 + n;
  T* k6 = k5 + n;
  T* k7 = k6 + n;
  T* k8 = k7 + n;
  T* y = y_.data();
  for (int i = 0; i < n; ++i) y[i] = x[i] + h * (C::a21 * k1[i]);
  eval(t + (tl + C::c2 * h), y, k2);
  for (int i = 0; i < n; ++i) y[i] = x[i] + h * (C::a31 * k1[i] + C::a32 * k2[i]);
  eval(t + (tl + C::c3 * h), y, k3);
  for (int i = 0; i < n; ++i) y[i] = x[i] + h * (C::a41 * k1[i] + C::a42 * k2[i] + C::a43 * k3[i]);
  eval(t + (tl + C::c4 * h), y, k4);
  for (int i = 0; i < n; ++i) y[i] = x[i] + h * (C::a51 * k1[i] + C::a52 * k2[i] + C::a53 * k3[i] + C::a54 * k4[i]);
  eval(t + (tl + C::c5 * h), y, k5);
  for (int i = 0; i < n; ++i)
    y[i] = x[i] + h * (C::a61 * k1[i] + C::a62 * k2[i] + C::a63 * k3[i] + C::a64 * k4[i] + C::a65 * k5[i]);
  eval(t + (tl + h), y, k6);
  for (int i = 0; i < n; ++i) y[i] = x[i] + h * (C::a71 * k1[i] + C::a73 * k3[i] + C::a74 * k4[i] + C::a75 * k5[i]);
  eval(time_.value(), y, k7);  // c7 = 0
  for (int i = 0; i < n; ++i)
    y[i] = x[i] +
           h * (C::a81 * k1[i] + C::a82 * k2[i] + C::a83 * k3[i] + C::a84 * k4[i] + C::a85 * k5[i] + C::a87 * k7[i]);
  eval(t + (tl + h), y, k8);

  T err = T(0);
  const T he = h * C::e;
  T* ev = err_.data();
  for (int i = 0; i < n; ++i) {
    ev[i] = he * ((k7[i] + k8[i]) - (k1[i] + k6[i]));
    const T q = abs_value(ev[i]) / scale_[i];
    if (q > err || q != q) err = q;  // a NaN sticks
  }
  if (!(err <= math::max_value<T>())) return math::infinity<T>();

  T* xn = slot.x.data();
  T* lo = slot.x_lo.data();
  const T* xlo = state_lo_.data();
  bool finite = true;
  for (int i = 0; i < n; ++i) {
    const T d = h * (C::b1 * k1[i] + C::b3 * k3[i] + C::b4 * k4[i] + C::b5 * k5[i] + C::b6 * k6[i]);
    if (options_.compensated) {
      xn[i] = two_sum(x[i], d + xlo[i], lo[i]);
    } else {
      xn[i] = x[i] + d;
      lo[i] = T(0);
    }
    finite = finite && math::isfinite(xn[i]);
  }
  slot.s = h;
  return finite ? err : math::infinity<T>();
}

template <class T>
void RkfIntegrator<T>::trial(T s, Slot& slot) {
  using C = Coef<T>;
  const int n = n_;
  const T t = time_.hi(), tl = time_.lo();
  const T* x = state_.data();
  const T* k1 = k1_.data();
  T* k2 = k_.data();
  T* k3 = k2 + n;
  T* k4 = k3 + n;
  T* k5 = k4 + n;
  T* k6 = k5 + n;
  T* y = y_.data();
  const T h = s;
  for (int i = 0; i < n; ++i) y[i] = x[i] + h * (C::a21 * k1[i]);
  eval(t + (tl + C::c2 * h), y, k2);
  for (int i = 0; i < n; ++i) y[i] = x[i] + h * (C::a31 * k1[i] + C::a32 * k2[i]);
  eval(t + (tl + C::c3 * h), y, k3);
  for (int i = 0; i < n; ++i) y[i] = x[i] + h * (C::a41 * k1[i] + C::a42 * k2[i] + C::a43 * k3[i]);
  eval(t + (tl + C::c4 * h), y, k4);
  for (int i = 0; i < n; ++i) y[i] = x[i] + h * (C::a51 * k1[i] + C::a52 * k2[i] + C::a53 * k3[i] + C::a54 * k4[i]);
  eval(t + (tl + C::c5 * h), y, k5);
  for (int i = 0; i < n; ++i)
    y[i] = x[i] + h * (C::a61 * k1[i] + C::a62 * k2[i] + C::a63 * k3[i] + C::a64 * k4[i] + C::a65 * k5[i]);
  eval(t + (tl + h), y, k6);
  T* xn = slot.x.data();
  T* lo = slot.x_lo.data();
  const T* xlo = state_lo_.data();
  for (int i = 0; i < n; ++i) {
    const T d = h * (C::b1 * k1[i] + C::b3 * k3[i] + C::b4 * k4[i] + C::b5 * k5[i] + C::b6 * k6[i]);
    if (options_.compensated) {
      xn[i] = two_sum(x[i], d + xlo[i], lo[i]);
    } else {
      xn[i] = x[i] + d;
      lo[i] = T(0);
    }
  }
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

// ---------------------------------------------------------------- G-stop

template <class T>
bool RkfIntegrator<T>::locatable(int fn) const {
  if (fn < n_sw_) return options_.gstop;
  return options_.gstop || options_.locate_events ||
         (options_.locate_stop_events && ev_stops_[static_cast<std::size_t>(fn - n_sw_)]);
}

template <class T>
bool RkfIntegrator<T>::crosses(int fn, const Slot& slot, int direction) const {
  const T v = slot.g[static_cast<std::size_t>(fn)];
  if (fn < n_sw_) {
    if (!options_.gstop || !(v == v)) return false;
    if (rhs_.region_for(fn, v) == rhs_.switch_set(fn).region) return false;
    // Just switched at p, the argument still within rounding of p on the old
    // side: not a crossing back.
    const std::size_t k = static_cast<std::size_t>(fn);
    return !(sw_held_[k] && abs_value(v - fired_point_[k]) <= hair_[k]);
  }
  return event_crosses(fn - n_sw_, v, direction);
}

template <class T>
bool RkfIntegrator<T>::event_crosses(int j, T v, int direction) const {
  const int s0 = sig_[static_cast<std::size_t>(j)];
  if (s0 == 0 || !(v == v)) return false;
  if (sign_of(v) == s0) return false;
  // A function held on its root crosses only once clear of it.
  if (hair_held_[static_cast<std::size_t>(j)] && abs_value(v) <= hair_[static_cast<std::size_t>(n_sw_ + j)])
    return false;
  const bool up = (s0 < 0) == (direction > 0);
  return events::accepts(ev_dir_[static_cast<std::size_t>(j)], up ? events::Direction::up : events::Direction::down);
}

template <class T>
int RkfIntegrator<T>::crossing_side(int fn, const Slot& slot) const {
  const SwitchSet<T>& s = rhs_.switch_set(fn);
  return rhs_.region_for(fn, slot.g[static_cast<std::size_t>(fn)]) > s.region ? 1 : -1;
}

template <class T>
T RkfIntegrator<T>::crossed_point(int fn, int side) const {
  if (fn >= n_sw_) return T(0);
  const SwitchSet<T>& s = rhs_.switch_set(fn);
  return s.points[static_cast<std::size_t>(side > 0 ? s.region : s.region - 1)];
}

template <class T>
int RkfIntegrator<T>::inside_sign(int fn, int side) const {
  if (fn < n_sw_) return side > 0 ? -1 : 1;
  return sig_[static_cast<std::size_t>(fn - n_sw_)];
}

template <class T>
T RkfIntegrator<T>::estimate(int fn, const Slot& slot) const {
  const int side = fn < n_sw_ ? crossing_side(fn, slot) : 0;
  const T p = crossed_point(fn, side);
  const T g_lo = g0_[static_cast<std::size_t>(fn)] - p;
  const T g_hi = slot.g[static_cast<std::size_t>(fn)] - p;
  if (sign_of(g_lo) != inside_sign(fn, side)) return T(0);
  const T s = abs_value(slot.s) * (g_lo / (g_lo - g_hi));
  return math::isfinite(s) ? s : T(0);
}

template <class T>
T RkfIntegrator<T>::g_tolerance(int fn, T p, T g_lo, T g_hi) const {
  if (options_.polish_roots) {
    // To rounding: g within its own rounding noise, estimated from the
    // magnitude of the argument (switches) or of g at the step start
    // (events); else the iteration ends on the time resolution.
    const T scale = fn < n_sw_ ? max_of(abs_value(p), abs_value(g_lo + p)) : abs_value(g_lo);
    return T(16) * math::epsilon<T>() * scale;
  }
  // The paper's |g| <= eps_abs, in the function's own units.
  const T scale = fn < n_sw_ ? abs_value(p) : max_of(abs_value(g_lo), abs_value(g_hi));
  return max_of(abs_min_, rel_min_ * scale);
}

template <class T>
typename RkfIntegrator<T>::Located RkfIntegrator<T>::locate(int fn, Slot* bound) {
  const std::int64_t calls_before = rhs_.calls();
  Located r;
  const int side = fn < n_sw_ ? crossing_side(fn, *bound) : 0;
  const T p = crossed_point(fn, side);
  const int in_sign = inside_sign(fn, side);
  const std::size_t k = static_cast<std::size_t>(fn);
  const T g_hi = bound->g[k] - p;
  const T tol = g_tolerance(fn, p, g0_[k] - p, g_hi);
  if (g_hi == T(0) || abs_value(g_hi) <= tol) {
    r.slot = bound;  // the bracket's end is on the root (within tolerance)
    return r;
  }
  // Scratch slots: the two that are not the bracket's end.
  Slot* scratch[2];
  int ns = 0;
  for (Slot& s : slots_)
    if (&s != bound && ns < 2) scratch[ns++] = &s;
  Slot* out = bound;  // newest sample on the outside (crossed) side
  auto free_slot = [&]() { return out == scratch[0] ? scratch[1] : scratch[0]; };
  const T t_abs = abs_value(time_.hi());
  auto time_tol = [&](T s) { return T(4) * math::epsilon<T>() * (t_abs + abs_value(s)); };

  T lo = T(0), f_lo = g0_[k] - p;
  T hi = bound->s, f_hi = g_hi;
  if (sign_of(f_lo) != in_sign) {
    // The start is not on the inside (rounding left the argument of a
    // switch just made on the far side of its point, or a fired event's
    // function starts on its root): find an inside sample first, halving
    // towards the start.
    T s = hi / T(2);
    bool found = false;
    for (int it = 0; it < 64 && !found; ++it) {
      if (abs_value(s) <= time_tol(s)) break;
      Slot* cur = free_slot();
      trial(s, *cur);
      const T f = cur->g[k] - p;
      if (f == f && sign_of(f) == in_sign) {
        lo = s;
        f_lo = f;
        found = true;
      } else {
        if (f == f) {
          hi = s;
          f_hi = f;
          out = cur;
        }
        s /= T(2);
      }
    }
    if (!found) {
      r.at_start = true;
      locate_calls_ += rhs_.calls() - calls_before;
      return r;
    }
  }

  T x0 = lo, f0 = f_lo, x1 = hi, f1 = f_hi;
  T x2 = x0 - f0 * (x1 - x0) / (f1 - f0);  // false position
  if (!strictly_between(x2, lo, hi)) x2 = lo + (hi - lo) / T(2);
  r.slot = out;
  for (int it = 1; it <= options_.max_iterations; ++it) {
    Slot* cur = free_slot();
    trial(x2, *cur);
    const T f2 = cur->g[k] - p;
    if (!(f2 == f2) || !math::isfinite(f2)) {
      // No value there: shrink towards the inside end.
      x2 = lo + (x2 - lo) / T(2);
      continue;
    }
    const bool inside = sign_of(f2) == in_sign;
    if (inside) {
      lo = x2;
    } else {
      hi = x2;
      out = cur;
    }
    // Converged: |g| within tolerance on the crossed side, or on the inside
    // when the inside end is not itself within tolerance of zero (else a
    // function that starts on a root just fired would "converge" at once
    // next to the start, short of its real crossing).
    if (f2 == T(0) || (abs_value(f2) <= tol && (!inside || abs_value(f_lo) > tol))) {
      r.slot = cur;
      break;
    }
    // Converged: the sign-change bracket is within the time resolution
    // (the sample on the crossed side is the cut).
    if (abs_value(hi - lo) <= T(4) * time_tol(hi)) {
      r.slot = out;
      break;
    }
    T x3 = muller_step(x0, f0, x1, f1, x2, f2);
    const T mid = lo + (hi - lo) / T(2);
    if (abs_value(x3 - x2) <= time_tol(x2)) {
      // Muller has converged from one side: a sample just past its root on
      // the other side closes the bracket (so the cut is on the crossed
      // side, to the resolution, and a root is confirmed, not assumed).
      const T d = T(2) * time_tol(x2);
      const T other = inside ? hi : lo;
      x3 = x2 + (other > x2 ? d : -d);
      if (!strictly_between(x3, lo, hi)) x3 = mid;
    } else if (!strictly_between(x3, lo, hi) || abs_value(x3 - x2) > abs_value(x2 - x1) / T(2)) {
      // Outside the bracket (or NaN), or the steps stopped shrinking (Muller
      // next to an extremum of g, two roots close together): bisect.
      x3 = mid;
    }
    x0 = x1;
    f0 = f1;
    x1 = x2;
    f1 = f2;
    x2 = x3;
    r.slot = out;
  }
  locate_calls_ += rhs_.calls() - calls_before;
  return r;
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
  const T t = time_.hi();
  int stop = -1;
  bool assigns = false;
  // 1. Switches (the list is in function order: switches first).
  for (int c = 0; c < n_firing_; ++c) {
    const Firing& f = firing_[static_cast<std::size_t>(c)];
    just_fired_[static_cast<std::size_t>(f.fn)] = 1;
    if (f.fn >= n_sw_) {
      assigns = assigns || ev_assigns_[static_cast<std::size_t>(f.fn - n_sw_)];
      continue;
    }
    const SwitchSet<T>& s = rhs_.switch_set(f.fn);
    const int from = s.region;
    if (f.to == from + 1) fired_point_[static_cast<std::size_t>(f.fn)] = s.points[static_cast<std::size_t>(from)];
    else if (f.to == from - 1) fired_point_[static_cast<std::size_t>(f.fn)] = s.points[static_cast<std::size_t>(f.to)];
    else fired_point_[static_cast<std::size_t>(f.fn)] = math::quiet_nan<T>();
    sw_held_[static_cast<std::size_t>(f.fn)] = 1;
    rhs_.set_region(f.fn, f.to);
    ++counts_[static_cast<std::size_t>(s.kind)];
    if (options_.log)
      log_.push_back(
          EventRecord<T>{t, s.kind, s.index, f.crossing, rhs_.log_value(f.fn, from), rhs_.log_value(f.fn, f.to)});
  }
  // 2. Model events: every assignment value first, then the actions.
  if (assigns) {
    const StepInputs<T> in = rhs_.inputs(time_.value());
    rhs_.kernel().action_values(state_.data(), in, values_.data());
  }
  for (int c = 0; c < n_firing_; ++c) {
    const Firing& f = firing_[static_cast<std::size_t>(c)];
    if (f.fn < n_sw_) continue;
    const int j = f.fn - n_sw_;
    // Sign after the crossing, in the direction of integration.
    sig_[static_cast<std::size_t>(j)] = f.crossing * direction;
    if (apply_event_actions(info().events[static_cast<std::size_t>(j)], values_.data(), state_.data(), state_lo_.data(),
                            rhs_.modes_data()) &&
        stop < 0)
      stop = j;
    ++counts_[static_cast<std::size_t>(EventKind::user)];
    if (options_.log) log_.push_back(EventRecord<T>{t, EventKind::user, j, f.crossing, -1, -1});
  }
  have_k1_ = false;
  return stop;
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
        const bool up = (s > 0) == (direction > 0);
        if (!events::accepts(ev_dir_[static_cast<std::size_t>(j)],
                             up ? events::Direction::up : events::Direction::down))
          continue;
        hair_[static_cast<std::size_t>(n_sw_ + j)] = T(0);
        firing_[static_cast<std::size_t>(n_firing_++)] = Firing{n_sw_ + j, up ? 1 : -1, 0};
      }
      if (n_firing_ > 0) {
        for (char& c : just_fired_) c = 0;
        const int stop = fire(direction);
        out.n_events = n_firing_;
        const IntegratorStatus st2 = start_point(direction, true);
        if (st2 != IntegratorStatus::Success) return fail(st2);
        if (stop >= 0) {
          out.status = IntegratorStatus::Stopped;
          out.stop_event = stop;
        }
        return out;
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
  for (int fn = 0; fn < n_fn(); ++fn) {
    at_bound_[static_cast<std::size_t>(fn)] = 0;
    const bool c = crosses(fn, *end, direction);
    candidate_[static_cast<std::size_t>(fn)] = c ? 1 : 0;
    cand_side_[static_cast<std::size_t>(fn)] = c && fn < n_sw_ ? crossing_side(fn, *end) : 0;
    if (!c) continue;
    if (locatable(fn)) primary = fn;
    else end_fire = true;
  }

  if (primary < 0) {
    store_hermite(*end);
    commit(*end);
    tiny_run_ = 0;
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
      // The sign before the crossing was -(the sign at the end) (commit set it).
      const int s_end = sig_[static_cast<std::size_t>(j)];
      const bool up = (s_end > 0) == (direction > 0);
      firing_[static_cast<std::size_t>(n_firing_++)] = Firing{fn, up ? 1 : -1, 0};
    }
    const int stop = fire(direction);
    out.n_events = n_firing_;
    const IntegratorStatus st = start_point(direction, true);
    if (st != IntegratorStatus::Success) return fail(st);
    if (stop >= 0) {
      out.status = IntegratorStatus::Stopped;
      out.stop_event = stop;
    }
    return out;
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
        const int crossing = side * direction;
        firing_[static_cast<std::size_t>(n_firing_++)] = Firing{pick, crossing, to};
      } else {
        const int j = pick - n_sw_;
        const bool up = (sig_[static_cast<std::size_t>(j)] < 0) == (direction > 0);
        hair_[static_cast<std::size_t>(pick)] = g_tolerance(pick, T(0), g0_[static_cast<std::size_t>(pick)], T(0));
        firing_[static_cast<std::size_t>(n_firing_++)] = Firing{pick, up ? 1 : -1, 0};
      }
      const int stop = fire(direction);
      out.n_events = n_firing_;
      out.h = T(0);
      const IntegratorStatus st = start_point(direction, true);
      if (st != IntegratorStatus::Success) return fail(st);
      if (stop >= 0) {
        out.status = IntegratorStatus::Stopped;
        out.stop_event = stop;
      } else if (options_.zeno_steps > 0 && ++tiny_run_ >= options_.zeno_steps) {
        out.status = IntegratorStatus::Zeno;
      }
      return out;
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
    tiny_run_ = 0;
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
      firing_[static_cast<std::size_t>(n_firing_++)] = Firing{fn, side * direction, rhs_.switch_set(fn).region + side};
    } else {
      const int j = fn - n_sw_;
      const bool up = (sig_[static_cast<std::size_t>(j)] < 0) == (direction > 0);
      const T g = cut.g[k];
      const T floor = T(8) * math::epsilon<T>() * abs_value(g0_[k]);
      hair_[k] = T(2) * max_of(max_of(g_tolerance(fn, T(0), g0_[k], g), abs_value(g)), floor);
      firing_[static_cast<std::size_t>(n_firing_++)] = Firing{fn, up ? 1 : -1, 0};
    }
  }
  // commit() sets every event's sign from the cut's values; fire() then
  // gives the firing ones their sign after the crossing.
  store_hermite(cut);
  const bool at_end = cut.s == h_full;
  commit(cut);
  lands = clipped && at_end;
  if (lands && target) time_ = ExtendedTime<T>(*target);  // events at the target are logged there
  const int stop = fire(direction);
  out.n_events = n_firing_;
  out.h = cut.s;
  out.t = time();
  const IntegratorStatus st = start_point(direction, true);
  if (st != IntegratorStatus::Success) return fail(st);
  if (stop >= 0) {
    out.status = IntegratorStatus::Stopped;
    out.stop_event = stop;
  } else {
    T zeno = options_.zeno_step;
    if (zeno == T(0)) zeno = T(1024) * math::epsilon<T>() * max_of(T(1), abs_value(time()));
    if (abs_value(cut.s) < zeno) {
      if (options_.zeno_steps > 0 && ++tiny_run_ >= options_.zeno_steps) out.status = IntegratorStatus::Zeno;
    } else {
      tiny_run_ = 0;
    }
  }
  return out;
}

template <class T>
StepResult<T> RkfIntegrator<T>::step(T max_h) {
  if (!(max_h == max_h) || max_h == T(0)) return {IntegratorStatus::InvalidInput, T(0), time()};
  require_tables();
  bool lands = false;
  return do_step(max_h > T(0) ? 1 : -1, abs_value(max_h), lands, nullptr);
}

template <class T>
template <class AfterStep>
RkResult<T> RkfIntegrator<T>::propagate(T t_end, AfterStep&& after_step) {
  require_tables();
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
      count_step(r, s);
      after_step();
    }
    if (!continues(r, s, options_.max_events)) break;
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

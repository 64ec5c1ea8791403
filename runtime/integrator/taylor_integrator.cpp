#include "runtime/integrator/taylor_integrator.hpp"

#include <stdexcept>
#include <string>
#include <utility>

#include "runtime/integrator/grid.hpp"

namespace taylorc {

const char* to_string(IntegratorStatus status) {
  switch (status) {
    case IntegratorStatus::Success: return "success";
    case IntegratorStatus::MaxSteps: return "max-steps";
    case IntegratorStatus::NonFinite: return "non-finite";
    case IntegratorStatus::StepTooSmall: return "step-too-small";
    case IntegratorStatus::InvalidInput: return "invalid-input";
    case IntegratorStatus::Stopped: return "stopped";
    case IntegratorStatus::TooManyEvents: return "too-many-events";
    case IntegratorStatus::Zeno: return "zeno";
  }
  return "unknown";
}

const char* to_string(StepControl control) {
  switch (control) {
    case StepControl::JorbaZou: return "jorba-zou";
    case StepControl::Paper: return "paper";
  }
  return "unknown";
}

std::string event_outcome(const KernelInfo& info, IntegratorStatus status, int stop_event) {
  if (status == IntegratorStatus::Success) return "t_end";
  if (status == IntegratorStatus::Stopped && stop_event >= 0)
    return info.events.at(static_cast<std::size_t>(stop_event)).name;
  return to_string(status);
}

namespace {

// When the last two coefficients give no bound (a polynomial solution), the
// step grows by this factor over the last one.
constexpr int kGrowthWithoutBound = 10;

template <class T>
T abs_value(T x) {
  return math::fabs(x);
}

void require(bool ok, const char* what) {
  if (!ok) throw std::invalid_argument(std::string("TaylorIntegrator: ") + what);
}

// Tolerance vector: the option's vector if given, else the scalar expanded.
template <class T>
Vector<T> expand_tolerance(const Vector<T>& given, T scalar, int n, const char* name) {
  if (given.size() == 0) return Vector<T>::Constant(n, scalar);
  if (given.size() != n)
    throw std::invalid_argument(std::string("TaylorIntegrator: ") + name + " must have one entry per state");
  return given;
}

// dst = src[0..n), which must have dst's size (no reallocation).
template <class T>
void assign_same_size(Vector<T>& dst, const T* src, Eigen::Index n, const char* what) {
  require(n == dst.size(), what);
  for (Eigen::Index i = 0; i < n; ++i) dst[i] = src[i];
}

template <class T>
Vector<T> to_vector(const std::vector<double>& v, int n) {
  Vector<T> out = Vector<T>::Zero(n);
  for (int i = 0; i < n && i < static_cast<int>(v.size()); ++i) out[i] = T(v[i]);
  return out;
}

}  // namespace

template <class T>
TaylorIntegrator<T>::TaylorIntegrator(const Kernel<T>& kernel, TaylorOptions<T> options)
    : kernel_(&kernel), options_(std::move(options)) {
  const KernelInfo& info = kernel.info();
  n_states_ = info.n_states;
  require(n_states_ > 0 && info.n_vars >= n_states_, "kernel has no states");
  require(options_.order == 0 || options_.order >= 2, "order must be 0 (automatic) or >= 2");
  require(options_.max_steps >= 0, "max_steps must be >= 0");
  require(math::isfinite(options_.max_step) && options_.max_step >= T(0), "max_step must be >= 0");
  require(math::isfinite(options_.min_step) && options_.min_step >= T(0), "min_step must be >= 0");

  abs_tol_ = expand_tolerance(options_.abs_tol, options_.tol_abs, n_states_, "abs_tol");
  rel_tol_ = expand_tolerance(options_.rel_tol, options_.tol_rel, n_states_, "rel_tol");
  T eps_min = math::infinity<T>();
  for (int i = 0; i < n_states_; ++i) {
    require(math::isfinite(abs_tol_[i]) && abs_tol_[i] > T(0), "absolute tolerances must be > 0");
    require(math::isfinite(rel_tol_[i]) && rel_tol_[i] >= T(0), "relative tolerances must be >= 0");
    if (abs_tol_[i] < eps_min) eps_min = abs_tol_[i];
    if (rel_tol_[i] > T(0) && rel_tol_[i] < eps_min) eps_min = rel_tol_[i];
  }
  order_ = options_.order != 0 ? options_.order : automatic_order(eps_min);
  controller_ = StepController<T>(options_.controller, order_, eps_min, options_.order == 0);

  tape_.assign(static_cast<std::size_t>(info.n_vars) * (order_ + 1), T(0));
  params_ = to_vector<T>(info.default_params, info.n_params);
  modes_ = to_vector<T>(info.default_modes, static_cast<int>(info.mode_names.size()));
  state_ = Vector<T>::Zero(n_states_);
  next_state_ = Vector<T>::Zero(n_states_);
  state_lo_ = Vector<T>::Zero(n_states_);
  next_lo_ = Vector<T>::Zero(n_states_);
  kernel.initial_state(params_.size() ? params_.data() : nullptr, state_.data());
  if (options_.dense_output) history_.reset(n_states_, order_);
  engine_.prepare(info, order_, options_.events, eps_min, "TaylorIntegrator");
}

template <class T>
void TaylorIntegrator<T>::set_time(T t) {
  time_ = ExtendedTime<T>(t);
  invalidate_steps();
  engine_.reset();
}

template <class T>
void TaylorIntegrator<T>::set_state(const Vector<T>& x) {
  require(x.size() == n_states_, "state size differs from the kernel's n_states");
  state_ = x;
  state_lo_.setZero();
  invalidate_steps();
  engine_.reset();
}

template <class T>
void TaylorIntegrator<T>::set_params(const Vector<T>& p) {
  assign_same_size(params_, p.data(), p.size(), "params size differs from the kernel's n_params");
  engine_.request_fresh();
}

template <class T>
void TaylorIntegrator<T>::set_params(const std::vector<T>& p) {
  assign_same_size(params_, p.data(), static_cast<Eigen::Index>(p.size()),
                   "params size differs from the kernel's n_params");
  engine_.request_fresh();
}

template <class T>
void TaylorIntegrator<T>::set_modes(const Vector<T>& m) {
  assign_same_size(modes_, m.data(), m.size(), "modes size differs from the kernel's modes");
  engine_.request_fresh();
}

template <class T>
void TaylorIntegrator<T>::set_modes(const std::vector<T>& m) {
  assign_same_size(modes_, m.data(), static_cast<Eigen::Index>(m.size()), "modes size differs from the kernel's modes");
  engine_.request_fresh();
}

template <class T>
void TaylorIntegrator<T>::set_table(int i, std::shared_ptr<const tables::Table> table) {
  engine_.set_table(i, std::move(table));
}

template <class T>
void TaylorIntegrator<T>::set_table(int i, tables::Table table) {
  engine_.set_table(i, std::make_shared<const tables::Table>(std::move(table)));
}

template <class T>
void TaylorIntegrator<T>::set_table(const std::string& name, tables::Table table) {
  set_table(engine_.layer().table_index(name), std::move(table));
}

template <class T>
std::string TaylorIntegrator<T>::event_name(const EventRecord<T>& r) const {
  return engine_.layer().name(r);
}

template <class T>
std::string TaylorIntegrator<T>::outcome(IntegratorStatus status, int stop_event) const {
  return engine_.layer().outcome(status, stop_event);
}

template <class T>
StepInputs<T> TaylorIntegrator<T>::step_inputs() const {
  StepInputs<T> in;
  in.t = time_.value();
  in.params = params_.size() ? params_.data() : nullptr;
  in.modes = modes_.size() ? modes_.data() : nullptr;
  engine_.fill(in);
  return in;
}

template <class T>
void TaylorIntegrator<T>::invalidate_steps() {
  have_dense_ = false;
  last_h_ = T(0);
  last_direction_ = 0;
  history_.clear();
}

template <class T>
void TaylorIntegrator<T>::compute_jet() {
  have_dense_ = false;  // the tape is about to change
  const int stride = order_ + 1;
  for (int i = 0; i < n_states_; ++i) tape_[i * stride] = state_[i];
  // Built per step (not cached) so that copies of the integrator stay valid.
  StepInputs<T> in = step_inputs();
  in.skip_outputs = 1;  // a step needs rows [0, n_step_vars) only
  kernel_->jet(tape_.data(), order_, in);
}

template <class T>
void TaylorIntegrator<T>::compute_selected_jet(int direction) {
  compute_jet();
  if (!engine_.selecting()) return;
  for (int pass = 0; pass <= engine_.n_switches() && engine_.select(tape_.data(), order_, direction, time_.hi());
       ++pass)
    compute_jet();
  engine_.end_selection();
}

template <class T>
typename TaylorIntegrator<T>::Proposal TaylorIntegrator<T>::choose_step(int direction, T bound) const {
  const StepEstimate<T> est = controller_.estimate(tape_.data(), n_states_, abs_tol_.data(), rel_tol_.data());
  if (!est.finite) return {IntegratorStatus::NonFinite, T(0)};
  const T inf = math::infinity<T>();
  T h = est.h;
  if (!(h < inf)) {
    // No bound from the coefficients: grow the last step, else take the
    // caller's bound, else a unit step on the scale of t.
    const T t_scale = abs_value(time_.hi()) > T(1) ? abs_value(time_.hi()) : T(1);
    h = last_h_ > T(0) ? T(kGrowthWithoutBound) * last_h_ : (bound < inf ? bound : t_scale);
  }
  if (options_.max_step > T(0) && h > options_.max_step) h = options_.max_step;
  // Too small: zero/NaN, below the user's minimum, subnormal, or lost in t.
  const T t = time_.hi();
  const T signed_h = direction > 0 ? h : -h;
  if (!(h > T(0)) || h < options_.min_step || h < math::min_normal<T>() || t + signed_h == t)
    return {IntegratorStatus::StepTooSmall, T(0)};
  if (!math::isfinite(t + signed_h)) return {IntegratorStatus::NonFinite, T(0)};  // t would overflow
  return {IntegratorStatus::Success, h};
}

template <class T>
IntegratorStatus TaylorIntegrator<T>::advance(T h) {
  const int stride = order_ + 1;
  // x + d as a compensated sum: the rounding error of each step is carried
  // in state_lo_ instead of accumulating as a random walk over the steps.
  // The increments go to next_lo_ first; each is read before its slot is
  // overwritten with the new low part.
  T* d = next_lo_.data();
  horner_increments(tape_.data(), stride, order_, n_states_, h, d);
  bool finite = true;
  for (int i = 0; i < n_states_; ++i) {
    const T x = two_sum(state_[i], d[i] + state_lo_[i], next_lo_[i]);
    next_state_[i] = x;
    finite = finite && math::isfinite(x);
  }
  if (!finite) return IntegratorStatus::NonFinite;  // state_ stays at the last finite step
  dense_t0_ = time_;
  dense_h_ = h;
  have_dense_ = true;
  state_.swap(next_state_);
  state_lo_.swap(next_lo_);
  time_.add(h);
  if (options_.dense_output) history_.append(dense());
  return IntegratorStatus::Success;
}

template <class T>
StepResult<T> TaylorIntegrator<T>::do_step(int direction, T bound, bool& lands) {
  lands = false;
  if (direction != last_direction_) {
    history_.clear();  // the history holds one direction
    last_direction_ = direction;
    engine_.request_fresh();  // ties on a breakpoint go the new way
  }
  const std::int64_t fired_before = engine_.fired_count();
  compute_selected_jet(direction);  // may switch branches after an event (logged)
  const Proposal p = choose_step(direction, bound);
  if (p.status != IntegratorStatus::Success) return {p.status, T(0), time()};
  T h_abs = p.h_abs;
  if (h_abs >= bound) {
    h_abs = bound;
    lands = true;
  }
  T h = direction > 0 ? h_abs : -h_abs;
  // G-stop: cut the step at the earliest root (possibly 0: an event right
  // at the start, handled without a step).
  typename EventEngine<T>::Hit hit;
  if (engine_.has_functions()) hit = engine_.find(tape_.data(), order_, h, time_.hi());
  if (hit.found || hit.limited) {
    if (hit.s != h) lands = false;
    h = hit.s;
  }
  if (h != T(0)) {
    const IntegratorStatus status = advance(h);
    if (status != IntegratorStatus::Success) {
      lands = false;
      return {status, T(0), time()};
    }
  }
  const bool has_functions = engine_.has_functions();
  if (has_functions) engine_.elapse(abs_value(h));  // else no cooldowns to run down
  // The controller's step, not the clipped one, feeds growth; after a cut,
  // at most the caller's bound (else repeated cuts would grow it unbounded).
  last_h_ = hit.found && p.h_abs > bound ? bound : p.h_abs;
  StepResult<T> out{IntegratorStatus::Success, h, time()};
  if (!hit.found) {
    // Without functions nothing is ever cut, so the Zeno run stays at 0.
    if (has_functions) engine_.note_step(false, abs_value(h), time());
    out.n_events = static_cast<int>(engine_.fired_count() - fired_before);
    return out;
  }
  typename EventEngine<T>::Target target;
  target.kernel = kernel_;
  target.t = time_.hi();
  target.x = state_.data();
  target.x_lo = state_lo_.data();
  target.modes = modes_.size() ? modes_.data() : nullptr;
  target.params = params_.size() ? params_.data() : nullptr;
  const typename EventEngine<T>::Fired fired = engine_.fire(tape_.data(), order_, target);
  out.n_events = static_cast<int>(engine_.fired_count() - fired_before);
  out.stop_event = fired.stop_event;
  if (fired.stop_event >= 0) out.status = IntegratorStatus::Stopped;
  else if (engine_.note_step(true, abs_value(h), time())) out.status = IntegratorStatus::Zeno;
  return out;
}

template <class T>
StepResult<T> TaylorIntegrator<T>::step(T max_h) {
  if (!(max_h == max_h) || max_h == T(0)) return {IntegratorStatus::InvalidInput, T(0), time()};
  engine_.require_tables();
  bool lands = false;
  return do_step(max_h > T(0) ? 1 : -1, abs_value(max_h), lands);
}

template <class T>
Propagation<T> TaylorIntegrator<T>::begin_propagation(T t_end) {
  engine_.require_tables();
  Propagation<T> p;
  p.t_end = t_end;
  p.result.t = time();
  if (!math::isfinite(t_end)) {
    p.result.status = IntegratorStatus::InvalidInput;
    p.done = true;
    return p;
  }
  p.direction = time_.distance_to(t_end) < T(0) ? -1 : 1;
  p.result.min_h = math::infinity<T>();
  return p;
}

template <class T>
template <class AfterStep>
bool TaylorIntegrator<T>::continue_propagation(Propagation<T>& p, AfterStep&& after_step) {
  if (p.done) return false;
  PropagateResult<T>& r = p.result;
  const T remaining = abs_value(time_.distance_to(p.t_end));
  bool more = true;
  if (remaining == T(0)) {
    time_ = ExtendedTime<T>(p.t_end);
    more = false;
  } else if (options_.max_steps != 0 && r.n_steps >= options_.max_steps) {
    r.status = IntegratorStatus::MaxSteps;
    more = false;
  } else {
    bool lands = false;
    const StepResult<T> s = do_step(p.direction, remaining, lands);
    // Failed steps take none; Stopped and Zeno end a step that was taken.
    const bool taken = s.h != T(0) || s.n_events > 0;
    if (taken) {
      if (lands) time_ = ExtendedTime<T>(p.t_end);
      discontinuity::count_step(r, s);  // an event at the start of a step is no step
      after_step();
    }
    more = discontinuity::continues(r, s, options_.events.max_events) && !lands;
  }
  if (!more) {
    if (r.n_steps == 0) r.min_h = T(0);
    r.t = time();
    p.done = true;
  }
  return more;
}

template <class T>
bool TaylorIntegrator<T>::continue_propagation(Propagation<T>& p) {
  return continue_propagation(p, [] {});
}

template <class T>
template <class AfterStep>
PropagateResult<T> TaylorIntegrator<T>::propagate(T t_end, AfterStep&& after_step) {
  Propagation<T> p = begin_propagation(t_end);
  while (continue_propagation(p, after_step)) {}
  return p.result;
}

template <class T>
PropagateResult<T> TaylorIntegrator<T>::propagate_until(T t_end) {
  return propagate(t_end, [] {});
}

template <class T>
GridResult<T> TaylorIntegrator<T>::propagate_grid(const std::vector<T>& grid) {
  GridResult<T> out;
  out.t = time();
  const std::size_t n_points = grid.size();
  const int direction = grid_direction(grid, [this](T t) { return time_.distance_to(t); });
  if (direction == 0) {
    out.status = IntegratorStatus::InvalidInput;
    return out;
  }

  out.states.resize(static_cast<Eigen::Index>(n_points), n_states_);
  std::size_t next = 0;
  // Fills the points up to the current time: polynomial inside the last
  // step, the state itself at its end.
  auto fill_reached = [&] {
    while (next < n_points) {
      const T ahead = direction * time_.distance_to(grid[next]);
      if (ahead > T(0)) break;
      T* row = out.states.row(static_cast<Eigen::Index>(next)).data();
      if (ahead == T(0) || !have_dense_) {
        for (int i = 0; i < n_states_; ++i) row[i] = state_[i];
      } else {
        dense().evaluate(grid[next], row);
      }
      ++next;
    }
  };
  fill_reached();
  const PropagateResult<T> r = propagate(grid.back(), fill_reached);
  out.status = r.status;
  out.t = r.t;
  out.n_steps = r.n_steps;
  out.n_events = r.n_events;
  out.stop_event = r.stop_event;
  out.states.conservativeResize(static_cast<Eigen::Index>(next), n_states_);
  return out;
}

template <class T>
StepPolynomial<T> TaylorIntegrator<T>::dense() const {
  if (!have_dense_) return {};
  return {tape_.data(), order_ + 1, order_, n_states_, dense_t0_.hi(), dense_t0_.lo(), dense_h_};
}

template <class T>
Vector<T> TaylorIntegrator<T>::evaluate_dense(T t) const {
  if (!have_dense_) throw std::logic_error("TaylorIntegrator::evaluate_dense: no step taken");
  Vector<T> x(n_states_);
  dense().evaluate(t, x.data());
  return x;
}

template class TaylorIntegrator<double>;
template class TaylorIntegrator<long double>;
#ifdef TAYLORC_HAS_FLOAT128
template class TaylorIntegrator<__float128>;
#endif

}  // namespace taylorc

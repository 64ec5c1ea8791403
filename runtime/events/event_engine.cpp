#include "runtime/events/event_engine.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "runtime/events/find_root.hpp"

namespace taylorc {

namespace {

void require(bool ok, const char* what) {
  if (!ok) throw std::invalid_argument(std::string("EventEngine: ") + what);
}

// The message is composed only on failure (prepare runs once per flight).
template <class Message>
void require_that(bool ok, Message&& what) {
  if (!ok) throw std::invalid_argument("EventEngine: " + what());
}

template <class T>
int sign_of(T v) {
  return (v > T(0)) - (v < T(0));
}

// sum_{k>=1} |c_k| H^k with powers[k] = H^k: four independent partial
// sums (no Horner dependency chain), the hot loop of a step without events.
template <class T>
T abs_tail(const T* c, const T* powers, int order) {
  T s0 = T(0), s1 = T(0), s2 = T(0), s3 = T(0);
  int k = 1;
  for (; k + 3 <= order; k += 4) {
    s0 += math::fabs(c[k]) * powers[k];
    s1 += math::fabs(c[k + 1]) * powers[k + 1];
    s2 += math::fabs(c[k + 2]) * powers[k + 2];
    s3 += math::fabs(c[k + 3]) * powers[k + 3];
  }
  for (; k <= order; ++k) s0 += math::fabs(c[k]) * powers[k];
  return (s0 + s1) + (s2 + s3);
}

// |g0| > tail certainly excludes a zero on the step: the margin covers the
// rounding of the powers (k eps) and of the sum (order eps); NaN fails it.
template <class T>
bool excluded(T g0, T tail, int order) {
  const T margin = T(1) + T(4 * order + 8) * math::epsilon<T>();
  const T a = math::fabs(g0);
  return a > tail * margin && a <= math::max_value<T>();
}

// g(s) = sum_k g_k s^k (powers[k] = H^k, H = |h|) certainly has no zero on
// the step: g' keeps its sign there (|g_1| H > sum_{k>=2} k |g_k| H^k) and
// g has the same sign at both ends, each beyond the rounding of Horner's
// g(h) (a margin of 1e-9 of sum_k |g_k| H^k). Then g is farther from zero
// inside than at the ends, and every root finder finds nothing: the cheap
// check before the root isolation of a live function that cannot cross
// (a table knot ahead that the step does not reach). NaN fails it.
template <class T>
bool monotone_without_root(const T* g, const T* powers, int order, T h) {
  // The end's sign first: a function that crosses goes to its finder at once.
  T end = g[order];
  for (int k = order - 1; k >= 0; --k) end = end * h + g[k];
  if ((g[0] > T(0)) != (end > T(0))) return false;
  T lead = math::fabs(g[1]) * powers[1], slope_tail = T(0), size = math::fabs(g[0]) + lead;
  for (int k = 2; k <= order; ++k) {
    const T a = math::fabs(g[k]) * powers[k];
    slope_tail += T(k) * a;
    size += a;
  }
  const T margin = T(1e-9) * size;
  return lead - slope_tail > T(1e-9) * (lead + slope_tail) && math::fabs(g[0]) > margin && math::fabs(end) > margin &&
         size <= math::max_value<T>();
}

// Exit directions, in time, of the lower and upper point of a region.
events::Direction lower_exit(bool forward) { return forward ? events::Direction::down : events::Direction::up; }
events::Direction upper_exit(bool forward) { return forward ? events::Direction::up : events::Direction::down; }

// Sign of the motion of a row in the direction of integration: from its
// first non-zero coefficient c_m (m >= 1), (-1)^m for backward; 0 if none.
template <class T>
int motion(const T* row, int order, int direction) {
  for (int m = 1; m <= order; ++m) {
    const int s = sign_of(row[m]);
    if (s != 0) return direction > 0 || m % 2 == 0 ? s : -s;
  }
  return 0;
}

// (level / |c_m|)^(1/m) for the first m >= 1 with c_m != 0; 0 if none.
template <class T>
T time_to_change(const T* c, int order, T level) {
  if (!(level > T(0))) return T(0);
  for (int m = 1; m <= order; ++m) {
    const T a = math::fabs(c[m]);
    if (a == T(0)) continue;
    const T r = level / a;
    const T tau = m == 1 ? r : math::pow(r, T(1) / T(m));
    return math::isfinite(tau) ? tau : T(0);
  }
  return T(0);
}

}  // namespace

template <class T>
void EventEngine<T>::prepare(const KernelInfo& info, int order, const EventOptions<T>& options, T tolerance,
                             const char* who) {
  require(order >= 2, "order must be >= 2");
  require(math::isfinite(tolerance) && tolerance > T(0), "tolerance must be > 0");
  tolerance_ = tolerance;
  require(options.max_iterations > 0, "max_iterations must be > 0");
  require(math::isfinite(options.cooldown_factor) && options.cooldown_factor >= T(0),
          "cooldown_factor must be finite and >= 0");
  require(options.max_events >= 0 && options.zeno_steps >= 0, "event limits must be >= 0");
  require(math::isfinite(options.zeno_step) && options.zeno_step >= T(0), "zeno_step must be >= 0");
  options_ = options;
  gstop_ = options.gstop;
  root_options_ = {};
  root_options_.max_iterations = options.max_iterations;
  n_vars_ = info.n_vars;
  require_that(info.tables.size() == info.table_names.size(), [&] {
    return "the kernel has " + std::to_string(info.table_names.size()) + " tables but describes " +
           std::to_string(info.tables.size()) + " (KernelInfo::tables)";
  });
  layer_ = discontinuity::Layer<T>(info, who);
  layer_.init(state_, options.log);
  state_.jump.enabled = options.sensitivity_jumps;
  const std::size_t n_sw = static_cast<std::size_t>(layer_.n_switches());
  ref_.assign(n_sw, T(0));
  ref_tol_.assign(n_sw, T(0));
  same_arg_.assign(n_sw, 0);
  tails_.assign(n_sw, T(-1));
  for (std::size_t i = 0; i < n_sw; ++i) {
    std::size_t j = 0;
    while (state_.switches[j].arg_var != state_.switches[i].arg_var) ++j;
    same_arg_[i] = static_cast<int>(j);
  }

  events_.clear();
  for (int j = 0; j < layer_.n_events(); ++j) {
    const EventInfo& ev = info.events[static_cast<std::size_t>(j)];
    Event x;
    x.var = ev.var;
    require_that(ev.scale_vars.size() <= x.terms.size(),
                 [&] { return "event " + ev.name + " has more than two terms"; });
    for (std::size_t t = 0; t < ev.scale_vars.size(); ++t) {
      require_that(ev.scale_vars[t] >= 0 && ev.scale_vars[t] < info.n_vars,
                   [&] { return "event " + ev.name + ": term row out of range"; });
      x.terms[t] = ev.scale_vars[t];
    }
    x.direction = ev.direction;
    x.finder = ev.has_finder && !options.force_finder ? ev.finder : options.default_finder;
    x.assigns = layer_.event(j).assigns;
    events_.push_back(x);
  }

  g_.assign(static_cast<std::size_t>(order) + 1, T(0));
  shifted_.assign(static_cast<std::size_t>(order) + 1, T(0));
  powers_.assign(static_cast<std::size_t>(order) + 1, T(1));
  candidates_.assign(2 * n_sw + events_.size(), Candidate{});
  live_.assign(2 * n_sw + events_.size(), Live{});
  firing_.assign(2 * n_sw + events_.size(), discontinuity::Firing{});
  n_candidates_ = 0;
  reset();
}

template <class T>
void EventEngine<T>::reset() {
  fresh_ = true;
  check_jumps_ = false;
  state_.zeno_run = 0;
  for (Event& e : events_) {
    e.cool_left = e.cool_old = T(0);
    e.just_fired = e.moved = false;
  }
}

template <class T>
void EventEngine<T>::set_table(int i, std::shared_ptr<const tables::Table> table) {
  layer_.set_table(state_, i, std::move(table));
  fresh_ = true;
}

template <class T>
bool EventEngine<T>::select(const T* tape, int order, int direction, T t) {
  if (!selecting()) return false;
  const int stride = order + 1;
  const T eps16 = T(16) * math::epsilon<T>();
  bool changed = false;
  for (int i = 0; i < layer_.n_switches(); ++i) {
    const Switch& sw = state_.switches[static_cast<std::size_t>(i)];
    if (sw.arg_var < 0 || (sw.kind == EventKind::table && !state_.tables[static_cast<std::size_t>(sw.index)])) continue;
    const T* row = tape + static_cast<std::ptrdiff_t>(sw.arg_var) * stride;
    const T x = row[0];
    const int mot = motion(row, order, direction);
    const int from = sw.region;
    if (fresh_ || !gstop_) {
      const int r = discontinuity::Layer<T>::region_for(sw, x, mot);
      if (r != from) {
        layer_.set_region(state_, i, r);
        changed = true;
      }
      continue;
    }
    // After an event (check_jumps_): the branch was tracked up to here and
    // x should be the argument at the event, ref, up to the kernel's
    // rounding in recomputing it -- which can far exceed the polynomial's
    // (H = r - R_earth: ulp(r) ~ 1e-9 m against ulp(H) ~ 1e-11 m), so a jump
    // is a change beyond sqrt(eps) relative, and anything less is rounding.
    const T ref = ref_[static_cast<std::size_t>(i)], ref_tol = ref_tol_[static_cast<std::size_t>(i)];
    const T ax = math::fabs(x), aref = math::fabs(ref);
    const T jump_tol = std::max(ref_tol, math::sqrt(math::epsilon<T>()) * (ax > aref ? ax : aref));
    const int m = static_cast<int>(sw.points.size());
    int r = from, crossing = 0;
    if (!(math::fabs(x - ref) <= jump_tol)) {
      // The argument jumped (an assignment, or a switch it depends on).
      r = discontinuity::Layer<T>::region_for(sw, x, mot);
    } else {
      // On a point of its branch (within the polynomial's rounding) or past
      // it (within the recomputation's) and moving out through it: switch
      // now, as the G-stop search cannot see a crossing that rounding put
      // before the step (e.g. the event reversed the motion: a bounce on a
      // knot). Past a point but moving back in: keep, it re-enters at once.
      const T pad = ref_tol + eps16 * ax;
      if (from < m && mot > 0 && x >= sw.points[from] - (pad + eps16 * math::fabs(sw.points[from]))) {
        r = from + 1;
        crossing = direction;
      } else if (from > 0 && mot < 0 && x <= sw.points[from - 1] + (pad + eps16 * math::fabs(sw.points[from - 1]))) {
        r = from - 1;
        crossing = -direction;
      }
    }
    if (r != from) {
      layer_.set_region(state_, i, r);
      layer_.record_switch(state_, i, from, crossing, t);
      changed = true;
    }
  }
  return changed;
}

template <class T>
void EventEngine<T>::add_candidate(T s, int source, int side, events::Direction crossing) {
  candidates_[static_cast<std::size_t>(n_candidates_++)] =
      Candidate{s, source, side, crossing == events::Direction::up ? 1 : -1};
}

template <class T>
events::RootResult<T> EventEngine<T>::search(events::FinderKind kind, std::span<const T> g, T h,
                                             events::Direction direction, T window) {
  if (!(window > T(0))) return events::find_root(kind, g, h, direction, root_options_);
  // Search [window, |h|] only: g re-centred there.
  const T w = h > T(0) ? window : -window;
  std::copy(g.begin(), g.end(), shifted_.begin());
  const std::span<T> c(shifted_.data(), g.size());
  events::taylor_shift(c, w);
  events::RootResult<T> r = events::find_root(kind, std::span<const T>(c), h - w, direction, root_options_);
  r.s += w;
  return r;
}

template <class T>
T EventEngine<T>::convergence_limit(const T* row, int order, const T* powers, T scale) const {
  // The step over which the function's polynomial is accurate to the
  // integrator's tolerance in its own units, from its last two
  // coefficients (as Eq. 25 for the states): (eps_g / |c_j|)^(1/j), eps_g
  // relative to the function's size, its change over the step or the size
  // of its terms (`scale`), whichever is largest.
  const T H = powers[1];
  scale = std::max(scale, std::max(math::fabs(row[0]), math::fabs(row[1]) * H));
  const T eps_g = std::max(tolerance_ * scale, math::min_normal<T>());
  T limit = math::infinity<T>();
  for (int j = order - 1; j <= order; ++j) {
    const T a = math::fabs(row[j]);
    if (a == T(0)) continue;
    const T q = eps_g / a;
    // The caller takes min(H, limit): a limit that is certainly >= H (q >=
    // H^j with a margin far beyond the rounding of H^j and of exp(log(q)/j),
    // a few hundred ulp) changes nothing, so its log and exp are skipped.
    if (powers[j] >= math::min_normal<T>() && q >= powers[j] * (T(1) + T(1e-9))) {
      if (H < limit) limit = H;
      continue;
    }
    const T hj = math::exp(math::log(q) / T(j));
    if (hj < limit) limit = hj;
  }
  return limit;
}

template <class T>
int EventEngine<T>::live_alias(int n_live, int arg_var, int side, T point) const {
  for (int l = 0; l < n_live; ++l) {
    const Live& x = live_[static_cast<std::size_t>(l)];
    if (x.var == arg_var && x.side == side && x.point == point && x.alias < 0) return l;
  }
  return -1;
}

template <class T>
T EventEngine<T>::terms_scale(const Event& e, const T* tape, int stride) const {
  T s = T(0);
  for (int v : e.terms)
    if (v >= 0) s = std::max(s, math::fabs(tape[static_cast<std::ptrdiff_t>(v) * stride]));
  return s;
}

template <class T>
typename EventEngine<T>::Hit EventEngine<T>::find(const T* tape, int order, T h, T t0) {
  n_candidates_ = 0;
  if (!(h != T(0))) return {};
  const int stride = order + 1;
  const T H = math::fabs(h);
  // H^k once per step for every exclusion test (an overflow to inf only
  // makes the tests fail, and the finders decide).
  T power = T(1);
  for (int k = 1; k <= order; ++k) powers_[static_cast<std::size_t>(k)] = power *= H;
  const T* powers = powers_.data();
  const int n_sw = layer_.n_switches();
  auto row_of = [&](int var) { return tape + static_cast<std::ptrdiff_t>(var) * stride; };

  // Pass 1: the fast exclusion test for every function; the others are
  // live, and their polynomials must be accurate over the step searched.
  int n_live = 0;
  T limit = H;
  auto live = [&](int source, int side, const T* row, T scale) {
    live_[static_cast<std::size_t>(n_live++)] = Live{source, side};
    if (options_.control_functions) limit = std::min(limit, convergence_limit(row, order, powers, scale));
  };
  // A switch's function: its argument row less a point. Switches on the
  // same row share the tail, and those on the same point too the search
  // (the same polynomial: a duplicate's limit and root are the first's).
  auto live_switch = [&](int i, int side, int var, T point) {
    const int alias = live_alias(n_live, var, side, point);
    if (alias >= 0) live_[static_cast<std::size_t>(n_live++)] = Live{i, side, alias};
    else live(i, side, row_of(var), T(0));
    Live& x = live_[static_cast<std::size_t>(n_live - 1)];
    x.var = var;
    x.point = point;
  };
  if (gstop_) {
    for (int i = 0; i < n_sw; ++i) {
      const Switch& sw = state_.switches[static_cast<std::size_t>(i)];
      T& tail = tails_[static_cast<std::size_t>(i)];
      tail = T(-1);
      if (sw.points.empty() || sw.arg_var < 0) continue;
      const T* row = row_of(sw.arg_var);
      // Shared by both points, and by the switches on the same argument.
      const T first = tails_[static_cast<std::size_t>(same_arg_[static_cast<std::size_t>(i)])];
      tail = first >= T(0) ? first : abs_tail(row, powers, order);
      if (sw.region > 0) {
        const T point = sw.points[static_cast<std::size_t>(sw.region - 1)];
        if (!excluded(row[0] - point, tail, order)) live_switch(i, -1, sw.arg_var, point);
      }
      if (sw.region < static_cast<int>(sw.points.size())) {
        const T point = sw.points[static_cast<std::size_t>(sw.region)];
        if (!excluded(row[0] - point, tail, order)) live_switch(i, +1, sw.arg_var, point);
      }
    }
  }
  for (std::size_t i = 0; i < events_.size(); ++i) {
    Event& e = events_[i];
    const T* row = row_of(e.var);
    if (e.just_fired) {
      // First jet after the event: how far the recomputed g misses zero --
      // unless an action moved g away (an assignment changed a value, and
      // |g_0| is beyond sqrt(eps) of the size of g's terms at the event):
      // then |g_0| is no rounding, and a window from it would hide the next
      // crossing (`x - 1.25 up -> x = x - 1`: |g_0| = 1, window 10).
      const bool jumped = e.moved && !(math::fabs(row[0]) <= math::sqrt(math::epsilon<T>()) * e.scale);
      e.cool_left = jumped ? e.cool_old : std::max(e.cool_old, window_from_start(row, order));
      e.just_fired = false;
    }
    if (e.cool_left >= H || excluded(row[0], abs_tail(row, powers, order), order)) continue;
    live(n_sw + static_cast<int>(i), 0, row, terms_scale(e, tape, stride));
  }
  if (n_live == 0) return {};

  // A live function whose series does not converge over the step (a
  // smaller radius than the states') would give false or missed roots:
  // search a shorter step, which the integrator then takes.
  bool limited = false;
  if (limit < H && math::isfinite(t0 + limit) && t0 + limit != t0 && limit > T(0)) {
    h = h > T(0) ? limit : -limit;
    limited = true;
  }

  // Pass 2: the finders on the live functions.
  const bool forward = h > T(0);
  const T H_search = math::fabs(h);
  for (int l = 0; l < n_live; ++l) {
    Live& x = live_[static_cast<std::size_t>(l)];
    if (x.source < n_sw) {
      if (x.alias >= 0) {
        const Live& a = live_[static_cast<std::size_t>(x.alias)];
        if (a.found)
          candidates_[static_cast<std::size_t>(n_candidates_++)] = Candidate{a.s, x.source, x.side, a.crossing};
        continue;
      }
      const Switch& sw = state_.switches[static_cast<std::size_t>(x.source)];
      const T* row = row_of(sw.arg_var);
      std::copy(row, row + order + 1, g_.begin());
      g_[0] = row[0] - x.point;
      x.found = false;
      if (monotone_without_root(g_.data(), powers, order, h)) continue;
      const events::Direction exit = x.side < 0 ? lower_exit(forward) : upper_exit(forward);
      const events::RootResult<T> r =
          search(options_.gstop_finder, std::span<const T>(g_.data(), g_.size()), h, exit, T(0));
      if (r.found) {
        add_candidate(r.s, x.source, x.side, r.crossing);
        x.found = true;
        x.s = r.s;
        x.crossing = candidates_[static_cast<std::size_t>(n_candidates_ - 1)].crossing;
      }
    } else {
      Event& e = events_[static_cast<std::size_t>(x.source - n_sw)];
      if (e.cool_left >= H_search) continue;
      if (!(e.cool_left > T(0)) && monotone_without_root(row_of(e.var), powers, order, h)) continue;
      const std::span<const T> g(row_of(e.var), static_cast<std::size_t>(order) + 1);
      const events::RootResult<T> r = search(e.finder, g, h, e.direction, e.cool_left);
      if (r.found) add_candidate(r.s, x.source, 0, r.crossing);
    }
  }
  if (n_candidates_ == 0) return limited ? Hit{false, h, true} : Hit{};

  // The earliest root, and everything within rounding of it.
  T best = math::infinity<T>();
  for (int c = 0; c < n_candidates_; ++c) best = std::min(best, math::fabs(candidates_[static_cast<std::size_t>(c)].s));
  const T delta = T(4) * math::epsilon<T>() * (math::fabs(t0) + best);
  int kept = 0;
  for (int c = 0; c < n_candidates_; ++c) {
    const Candidate& x = candidates_[static_cast<std::size_t>(c)];
    if (math::fabs(x.s) - best <= delta) candidates_[static_cast<std::size_t>(kept++)] = x;
  }
  n_candidates_ = kept;
  cut_ = h > T(0) ? std::min(best, H) : -std::min(best, H);
  return {true, cut_};
}

template <class T>
void EventEngine<T>::elapse(T h_abs) {
  for (Event& e : events_) e.cool_left = e.cool_left > h_abs ? e.cool_left - h_abs : T(0);
}

template <class T>
T EventEngine<T>::window_from_start(const T* row, int order) const {
  return time_to_change(row, order, options_.cooldown_factor * math::fabs(row[0]));
}

template <class T>
T EventEngine<T>::cooldown_at(const T* row, int order, T s) {
  // g re-centred at the root; its rounding level there.
  std::vector<T>& c = shifted_;
  std::copy(row, row + order + 1, c.begin());
  const std::span<const T> g(row, static_cast<std::size_t>(order) + 1);
  events::taylor_shift(std::span<T>(c.data(), c.size()), s);
  const T rounding = T(4) * math::epsilon<T>() * events::poly_eval_abs(g, s);
  const T tau = time_to_change(c.data(), order, options_.cooldown_factor * rounding);
  return std::max(tau, math::min_normal<T>());
}

template <class T>
typename EventEngine<T>::Fired EventEngine<T>::fire(const T* tape, int order, const Target& target) {
  const int stride = order + 1;
  const T eps16 = T(16) * math::epsilon<T>();
  const int n_sw = layer_.n_switches();
  // Every argument at the event, to tell a jump at the next step.
  for (int i = 0; i < n_sw; ++i) {
    const Switch& sw = state_.switches[static_cast<std::size_t>(i)];
    if (sw.arg_var < 0) continue;
    const std::size_t first = static_cast<std::size_t>(same_arg_[static_cast<std::size_t>(i)]);
    if (first < static_cast<std::size_t>(i)) {  // the same row: the same values
      ref_[static_cast<std::size_t>(i)] = ref_[first];
      ref_tol_[static_cast<std::size_t>(i)] = ref_tol_[first];
      continue;
    }
    const std::span<const T> row(tape + static_cast<std::ptrdiff_t>(sw.arg_var) * stride,
                                 static_cast<std::size_t>(order) + 1);
    ref_[static_cast<std::size_t>(i)] = events::poly_eval(row, cut_);
    ref_tol_[static_cast<std::size_t>(i)] = eps16 * events::poly_eval_abs(row, cut_);
  }
  check_jumps_ = true;

  // The firings, in source order (G-stops, then events); both points of one
  // region cannot both be crossed.
  int n_firing = 0, last = -1;
  for (int c = 0; c < n_candidates_; ++c) {
    const Candidate& x = candidates_[static_cast<std::size_t>(c)];
    if (x.source < n_sw) {
      if (x.source == last) continue;
      last = x.source;
      firing_[static_cast<std::size_t>(n_firing++)] = discontinuity::Firing{
          x.source, x.crossing, state_.switches[static_cast<std::size_t>(x.source)].region + x.side};
    } else {
      firing_[static_cast<std::size_t>(n_firing++)] = discontinuity::Firing{x.source, x.crossing, 0};
    }
  }
  discontinuity::FireAt<T> at;
  at.kernel = target.kernel;
  at.t_log = at.t_eval = target.t;
  at.x = target.x;
  at.x_lo = target.x_lo;
  at.modes = target.modes;
  at.params = target.params;
  const Fired f = layer_.fire(
      state_, std::span<const discontinuity::Firing>(firing_.data(), static_cast<std::size_t>(n_firing)), at);
  // The fired events' cooldowns, from the event step's polynomial.
  for (int c = 0; c < n_firing; ++c) {
    const int source = firing_[static_cast<std::size_t>(c)].fn;
    if (source < n_sw) continue;
    Event& e = events_[static_cast<std::size_t>(source - n_sw)];
    const T* row = tape + static_cast<std::ptrdiff_t>(e.var) * stride;
    e.cool_old = cooldown_at(row, order, cut_);
    e.cool_left = e.cool_old;
    e.just_fired = true;
    e.moved = f.moved;
    e.scale = events::poly_eval_abs(std::span<const T>(row, static_cast<std::size_t>(order) + 1), cut_);
  }
  return f;
}

template <class T>
bool EventEngine<T>::note_step(bool cut, T h_abs, T t) {
  return discontinuity::Layer<T>::note_step(state_, discontinuity::ZenoRule<T>{options_.zeno_steps, options_.zeno_step},
                                            cut, h_abs, t);
}

template class EventEngine<double>;
template class EventEngine<long double>;
#ifdef TAYLORC_HAS_FLOAT128
template class EventEngine<__float128>;
#endif

}  // namespace taylorc

#include "runtime/events/event_engine.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "runtime/events/event_actions.hpp"
#include "runtime/events/find_root.hpp"

namespace taylorc {

namespace {

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("EventEngine: " + what);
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
void EventEngine<T>::prepare(const KernelInfo& info, int order, const EventOptions<T>& options, T tolerance) {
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
  info_ = &info;
  n_vars_ = info.n_vars;
  auto valid_row = [&](int v) { return v >= 0 && v < info.n_vars; };

  require(static_cast<int>(info.piecewise.size()) == info.n_piecewise,
          "the kernel has " + std::to_string(info.n_piecewise) + " piecewise definitions but describes " +
              std::to_string(info.piecewise.size()) + " (KernelInfo::piecewise)");
  require(info.tables.size() == info.table_names.size(),
          "the kernel has " + std::to_string(info.table_names.size()) + " tables but describes " +
              std::to_string(info.tables.size()) + " (KernelInfo::tables)");
  switches_.clear();
  for (std::size_t p = 0; p < info.piecewise.size(); ++p) {
    const PiecewiseInfo& pw = info.piecewise[p];
    require(valid_row(pw.arg_var), "piecewise " + std::to_string(p) + ": argument row out of range");
    Switch sw;
    sw.kind = EventKind::piecewise;
    sw.index = static_cast<int>(p);
    sw.arg_var = pw.arg_var;
    for (std::size_t j = 0; j < pw.breakpoints.size(); ++j) {
      require(std::isfinite(pw.breakpoints[j]) && (j == 0 || pw.breakpoints[j] > pw.breakpoints[j - 1]),
              "piecewise " + std::to_string(p) + ": breakpoints must be finite and increasing");
      sw.points.push_back(T(pw.breakpoints[j]));
    }
    switches_.push_back(std::move(sw));
  }
  n_tables_ = static_cast<int>(info.tables.size());
  for (int i = 0; i < n_tables_; ++i) {
    // -1: the table is declared but not used (no argument, nothing to switch).
    const int arg = info.tables[static_cast<std::size_t>(i)].arg_var;
    require(arg == -1 || valid_row(arg),
            "table '" + info.tables[static_cast<std::size_t>(i)].name + "': argument row out of range");
    Switch sw;
    sw.kind = EventKind::table;
    sw.index = i;
    sw.arg_var = info.tables[static_cast<std::size_t>(i)].arg_var;
    switches_.push_back(std::move(sw));
  }
  branches_.assign(info.piecewise.size(), 0);
  segment_data_.assign(static_cast<std::size_t>(n_tables_) * kTableSegmentStride, T(0));
  tables_.assign(static_cast<std::size_t>(n_tables_), nullptr);

  events_.clear();
  check_event_actions(info, "EventEngine");
  for (const EventInfo& ev : info.events) {
    Event x;
    x.var = ev.var;
    x.direction = ev.direction;
    x.finder = ev.has_finder && !options.force_finder ? ev.finder : options.default_finder;
    x.assigns = event_assigns(ev);
    events_.push_back(x);
  }
  values_.assign(static_cast<std::size_t>(info.n_action_values), T(0));

  g_.assign(static_cast<std::size_t>(order) + 1, T(0));
  shifted_.assign(static_cast<std::size_t>(order) + 1, T(0));
  powers_.assign(static_cast<std::size_t>(order) + 1, T(1));
  candidates_.assign(2 * switches_.size() + events_.size(), Candidate{});
  live_.assign(2 * switches_.size() + events_.size(), Live{});
  n_candidates_ = 0;
  log_.clear();
  counts_ = {};
  fired_total_ = 0;
  reset();
}

template <class T>
void EventEngine<T>::reset() {
  fresh_ = true;
  check_jumps_ = false;
  tiny_run_ = 0;
  for (Event& e : events_) {
    e.cool_left = e.cool_old = T(0);
    e.just_fired = false;
  }
}

template <class T>
void EventEngine<T>::set_table(int i, std::shared_ptr<const tables::Table> table) {
  if (i < 0 || i >= n_tables_) throw std::out_of_range("EventEngine: no table " + std::to_string(i));
  require(table != nullptr, "set_table: null table");
  Switch& sw = switches_[branches_.size() + static_cast<std::size_t>(i)];
  sw.points.clear();
  for (Eigen::Index k = 0; k < table->knots().size(); ++k) sw.points.push_back(T(table->knots()[k]));
  tables_[static_cast<std::size_t>(i)] = std::move(table);
  set_region(sw, 0);
  fresh_ = true;
}

template <class T>
const tables::Table* EventEngine<T>::table(int i) const {
  return tables_.at(static_cast<std::size_t>(i)).get();
}

template <class T>
int EventEngine<T>::missing_table() const {
  for (int i = 0; i < n_tables_; ++i)
    if (!tables_[static_cast<std::size_t>(i)]) return i;
  return -1;
}

template <class T>
int EventEngine<T>::segment(int table) const {
  return switches_.at(branches_.size() + static_cast<std::size_t>(table)).region - 1;
}

template <class T>
std::int64_t EventEngine<T>::gstop_count(EventKind kind) const {
  return counts_[static_cast<std::size_t>(kind)];
}

template <class T>
int EventEngine<T>::choose_region(const Switch& sw, T x, int motion_sign) const {
  const auto begin = sw.points.begin(), end = sw.points.end();
  // Moving down: a point equal to x is above (x leaves it downwards).
  if (motion_sign < 0) return static_cast<int>(std::lower_bound(begin, end, x) - begin);
  const int r = static_cast<int>(std::upper_bound(begin, end, x) - begin);
  // At rest on the last knot a table stays in its last segment (Table::segment).
  if (motion_sign == 0 && sw.kind == EventKind::table && !sw.points.empty() && x == sw.points.back()) return r - 1;
  return r;
}

template <class T>
void EventEngine<T>::set_region(Switch& sw, int region) {
  sw.region = region;
  if (sw.kind == EventKind::piecewise) {
    branches_[static_cast<std::size_t>(sw.index)] = region;
  } else if (const tables::Table* t = tables_[static_cast<std::size_t>(sw.index)].get()) {
    t->write_segment(region - 1, segment_data_.data() + static_cast<std::size_t>(sw.index) * kTableSegmentStride);
  }
}

template <class T>
void EventEngine<T>::record_switch(const Switch& sw, int from, int crossing, T t) {
  const int offset = sw.kind == EventKind::table ? -1 : 0;  // region -> segment
  ++fired_total_;
  ++counts_[static_cast<std::size_t>(sw.kind)];
  if (options_.log) log_.push_back(EventRecord<T>{t, sw.kind, sw.index, crossing, from + offset, sw.region + offset});
}

template <class T>
bool EventEngine<T>::select(const T* tape, int order, int direction, T t) {
  if (!selecting()) return false;
  const int stride = order + 1;
  const T eps16 = T(16) * math::epsilon<T>();
  bool changed = false;
  for (Switch& sw : switches_) {
    if (sw.arg_var < 0 || (sw.kind == EventKind::table && !tables_[static_cast<std::size_t>(sw.index)])) continue;
    const T* row = tape + static_cast<std::ptrdiff_t>(sw.arg_var) * stride;
    const T x = row[0];
    const int mot = motion(row, order, direction);
    const int from = sw.region;
    if (fresh_ || !gstop_) {
      const int r = choose_region(sw, x, mot);
      if (r != from) {
        set_region(sw, r);
        changed = true;
      }
      continue;
    }
    // After an event (check_jumps_): the branch was tracked up to here and
    // x should be the argument at the event, ref, up to the kernel's
    // rounding in recomputing it -- which can far exceed the polynomial's
    // (H = r - R_earth: ulp(r) ~ 1e-9 m against ulp(H) ~ 1e-11 m), so a jump
    // is a change beyond sqrt(eps) relative, and anything less is rounding.
    const T ax = math::fabs(x), aref = math::fabs(sw.ref);
    const T jump_tol = std::max(sw.ref_tol, math::sqrt(math::epsilon<T>()) * (ax > aref ? ax : aref));
    const int m = static_cast<int>(sw.points.size());
    int r = from, crossing = 0;
    if (!(math::fabs(x - sw.ref) <= jump_tol)) {
      // The argument jumped (an assignment, or a switch it depends on).
      r = choose_region(sw, x, mot);
    } else {
      // On a point of its branch (within the polynomial's rounding) or past
      // it (within the recomputation's) and moving out through it: switch
      // now, as the G-stop search cannot see a crossing that rounding put
      // before the step (e.g. the event reversed the motion: a bounce on a
      // knot). Past a point but moving back in: keep, it re-enters at once.
      const T pad = sw.ref_tol + eps16 * ax;
      if (from < m && mot > 0 && x >= sw.points[from] - (pad + eps16 * math::fabs(sw.points[from]))) {
        r = from + 1;
        crossing = direction;
      } else if (from > 0 && mot < 0 && x <= sw.points[from - 1] + (pad + eps16 * math::fabs(sw.points[from - 1]))) {
        r = from - 1;
        crossing = -direction;
      }
    }
    if (r != from) {
      set_region(sw, r);
      record_switch(sw, from, crossing, t);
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
T EventEngine<T>::convergence_limit(const T* row, int order, T H) const {
  // The step over which the function's polynomial is accurate to the
  // integrator's tolerance in its own units, from its last two
  // coefficients (as Eq. 25 for the states): (eps_g / |c_j|)^(1/j).
  const T scale = std::max(math::fabs(row[0]), math::fabs(row[1]) * H);
  const T eps_g = std::max(tolerance_ * scale, math::min_normal<T>());
  T limit = math::infinity<T>();
  for (int j = order - 1; j <= order; ++j) {
    const T a = math::fabs(row[j]);
    if (a == T(0)) continue;
    const T hj = math::exp(math::log(eps_g / a) / T(j));
    if (hj < limit) limit = hj;
  }
  return limit;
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
  const int n_sw = static_cast<int>(switches_.size());
  auto row_of = [&](int var) { return tape + static_cast<std::ptrdiff_t>(var) * stride; };

  // Pass 1: the fast exclusion test for every function; the others are
  // live, and their polynomials must be accurate over the step searched.
  int n_live = 0;
  T limit = H;
  auto live = [&](int source, int side, const T* row) {
    live_[static_cast<std::size_t>(n_live++)] = Live{source, side};
    if (options_.control_functions) limit = std::min(limit, convergence_limit(row, order, H));
  };
  if (gstop_) {
    for (int i = 0; i < n_sw; ++i) {
      const Switch& sw = switches_[static_cast<std::size_t>(i)];
      if (sw.points.empty() || sw.arg_var < 0) continue;
      const T* row = row_of(sw.arg_var);
      const T tail = abs_tail(row, powers, order);  // shared by both points
      if (sw.region > 0 && !excluded(row[0] - sw.points[static_cast<std::size_t>(sw.region - 1)], tail, order))
        live(i, -1, row);
      if (sw.region < static_cast<int>(sw.points.size()) &&
          !excluded(row[0] - sw.points[static_cast<std::size_t>(sw.region)], tail, order))
        live(i, +1, row);
    }
  }
  for (std::size_t i = 0; i < events_.size(); ++i) {
    Event& e = events_[i];
    const T* row = row_of(e.var);
    if (e.just_fired) {
      // First jet after the event: how far the recomputed g misses zero.
      e.cool_left = std::max(e.cool_old, window_from_start(row, order));
      e.just_fired = false;
    }
    if (e.cool_left >= H || excluded(row[0], abs_tail(row, powers, order), order)) continue;
    live(n_sw + static_cast<int>(i), 0, row);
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
    const Live& x = live_[static_cast<std::size_t>(l)];
    if (x.source < n_sw) {
      const Switch& sw = switches_[static_cast<std::size_t>(x.source)];
      const T* row = row_of(sw.arg_var);
      std::copy(row, row + order + 1, g_.begin());
      g_[0] = row[0] - sw.points[static_cast<std::size_t>(x.side < 0 ? sw.region - 1 : sw.region)];
      const events::Direction exit = x.side < 0 ? lower_exit(forward) : upper_exit(forward);
      const events::RootResult<T> r =
          search(options_.gstop_finder, std::span<const T>(g_.data(), g_.size()), h, exit, T(0));
      if (r.found) add_candidate(r.s, x.source, x.side, r.crossing);
    } else {
      Event& e = events_[static_cast<std::size_t>(x.source - n_sw)];
      if (e.cool_left >= H_search) continue;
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
  Fired out;
  const int stride = order + 1;
  const T eps16 = T(16) * math::epsilon<T>();
  const int n_sw = static_cast<int>(switches_.size());
  // Every argument at the event, to tell a jump at the next step.
  for (Switch& sw : switches_) {
    if (sw.arg_var < 0) continue;
    const std::span<const T> row(tape + static_cast<std::ptrdiff_t>(sw.arg_var) * stride,
                                 static_cast<std::size_t>(order) + 1);
    sw.ref = events::poly_eval(row, cut_);
    sw.ref_tol = eps16 * events::poly_eval_abs(row, cut_);
  }
  check_jumps_ = true;

  // 1. G-stops, in switch order (the candidates are in source order).
  int last = -1;
  bool any_event = false, assigns = false;
  for (int c = 0; c < n_candidates_; ++c) {
    const Candidate& x = candidates_[static_cast<std::size_t>(c)];
    if (x.source >= n_sw) {
      any_event = true;
      assigns = assigns || events_[static_cast<std::size_t>(x.source - n_sw)].assigns;
      continue;
    }
    if (x.source == last) continue;  // both points of one region: cannot both be crossed
    last = x.source;
    Switch& sw = switches_[static_cast<std::size_t>(x.source)];
    const int from = sw.region;
    set_region(sw, from + x.side);
    record_switch(sw, from, x.crossing, target.t);
    ++out.n;
  }
  if (!any_event) return out;

  // 2. Model events: values first, then the actions in order.
  if (assigns) {
    StepInputs<T> in;
    in.t = target.t;
    in.params = target.params;
    in.modes = target.modes;
    fill(in);
    target.kernel->action_values(target.x, in, values_.data());
  }
  for (int c = 0; c < n_candidates_; ++c) {
    const Candidate& x = candidates_[static_cast<std::size_t>(c)];
    if (x.source < n_sw) continue;
    const int index = x.source - n_sw;
    Event& e = events_[static_cast<std::size_t>(index)];
    e.cool_old = cooldown_at(tape + static_cast<std::ptrdiff_t>(e.var) * stride, order, cut_);
    e.cool_left = e.cool_old;
    e.just_fired = true;
    if (apply_event_actions(info_->events[static_cast<std::size_t>(index)], values_.data(), target.x, target.x_lo,
                            target.modes) &&
        out.stop_event < 0)
      out.stop_event = index;
    out.assigned = out.assigned || e.assigns;
    ++out.n;
    ++fired_total_;
    if (options_.log) log_.push_back(EventRecord<T>{target.t, EventKind::user, index, x.crossing, -1, -1});
  }
  return out;
}

template <class T>
bool EventEngine<T>::note_step(bool cut, T h_abs, T t) {
  if (!cut) {
    tiny_run_ = 0;
    return false;
  }
  const T scale = math::fabs(t) > T(1) ? math::fabs(t) : T(1);
  const T limit = options_.zeno_step > T(0) ? options_.zeno_step : T(1024) * math::epsilon<T>() * scale;
  tiny_run_ = h_abs <= limit ? tiny_run_ + 1 : 0;
  return options_.zeno_steps > 0 && tiny_run_ >= options_.zeno_steps;
}

template class EventEngine<double>;
template class EventEngine<long double>;
#ifdef TAYLORC_HAS_FLOAT128
template class EventEngine<__float128>;
#endif

}  // namespace taylorc

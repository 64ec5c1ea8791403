#include "runtime/discontinuity/layer.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "runtime/discontinuity/event_actions.hpp"

namespace taylorc::discontinuity {

template <class T>
Layer<T>::Layer(const KernelInfo& info, const char* who) : info_(&info), who_(who) {
  // The message is composed only on failure (a layer is made per flight).
  const auto require = [who](bool ok, auto&& what) {
    if (!ok) throw std::invalid_argument(std::string(who) + ": " + what());
  };
  require(static_cast<int>(info.piecewise.size()) == info.n_piecewise, [&] {
    return "the kernel has " + std::to_string(info.n_piecewise) + " piecewise definitions but describes " +
           std::to_string(info.piecewise.size()) + " (KernelInfo::piecewise)";
  });
  const auto valid_row = [&](int v) { return v >= 0 && v < info.n_vars; };
  for (std::size_t p = 0; p < info.piecewise.size(); ++p) {
    const PiecewiseInfo& pw = info.piecewise[p];
    require(valid_row(pw.arg_var), [&] { return "piecewise " + std::to_string(p) + ": argument row out of range"; });
    for (std::size_t j = 0; j < pw.breakpoints.size(); ++j)
      require(std::isfinite(pw.breakpoints[j]) && (j == 0 || pw.breakpoints[j] > pw.breakpoints[j - 1]),
              [&] { return "piecewise " + std::to_string(p) + ": breakpoints must be finite and increasing"; });
  }
  for (const TableInfo& t : info.tables)
    require(t.arg_var == -1 || valid_row(t.arg_var),
            [&] { return "table '" + t.name + "': argument row out of range"; });
  n_piecewise_ = static_cast<int>(info.piecewise.size());
  n_tables_ = static_cast<int>(info.tables.size());
  check_event_actions(info, who);
  for (const EventInfo& e : info.events)
    events_.push_back(EventTraits{e.var, e.direction, event_stops(e), event_assigns(e)});
}

template <class T>
void Layer<T>::init(State<T>& s, bool keep_log) const {
  const KernelInfo& info = *info_;
  s.switches.clear();
  for (int p = 0; p < n_piecewise_; ++p) {
    const PiecewiseInfo& pw = info.piecewise[static_cast<std::size_t>(p)];
    Switch<T> sw;
    sw.kind = EventKind::piecewise;
    sw.index = p;
    sw.arg_var = pw.arg_var;
    for (double b : pw.breakpoints) sw.points.push_back(T(b));
    s.switches.push_back(std::move(sw));
  }
  for (int i = 0; i < n_tables_; ++i) {
    Switch<T> sw;
    sw.kind = EventKind::table;
    sw.index = i;
    sw.arg_var = info.tables[static_cast<std::size_t>(i)].arg_var;
    s.switches.push_back(std::move(sw));
  }
  s.branches.assign(static_cast<std::size_t>(n_piecewise_), 0);
  s.segment_data.assign(static_cast<std::size_t>(n_tables_) * kTableSegmentStride, T(0));
  s.tables.assign(static_cast<std::size_t>(n_tables_), nullptr);
  s.values.assign(static_cast<std::size_t>(info.n_action_values), T(0));
  s.log.clear();
  s.keep_log = keep_log;
  s.counts = {};
  s.fired = 0;
  s.zeno_run = 0;
  jump_init(info, s.jump);
}

template <class T>
void Layer<T>::set_table(State<T>& s, int i, std::shared_ptr<const tables::Table> table) const {
  if (i < 0 || i >= n_tables_) throw std::out_of_range(std::string(who_) + ": no table " + std::to_string(i));
  if (!table) throw std::invalid_argument(std::string(who_) + ": set_table: null table");
  const int sw_index = n_piecewise_ + i;
  Switch<T>& sw = s.switches[static_cast<std::size_t>(sw_index)];
  const Eigen::VectorXd& knots = table->knots();
  sw.points.resize(static_cast<std::size_t>(knots.size()));
  for (Eigen::Index k = 0; k < knots.size(); ++k) sw.points[static_cast<std::size_t>(k)] = T(knots[k]);
  s.tables[static_cast<std::size_t>(i)] = std::move(table);
  set_region(s, sw_index, 0);
}

template <class T>
int Layer<T>::table_index(const std::string& name) const {
  for (int i = 0; i < n_tables_; ++i)
    if (info_->tables[static_cast<std::size_t>(i)].name == name) return i;
  throw std::out_of_range(std::string(who_) + ": the model has no table '" + name + "'");
}

template <class T>
int Layer<T>::missing_table(const State<T>& s) const {
  for (int i = 0; i < n_tables_; ++i)
    if (!s.tables[static_cast<std::size_t>(i)]) return i;
  return -1;
}

template <class T>
void Layer<T>::require_tables(const State<T>& s) const {
  const int i = missing_table(s);
  if (i >= 0)
    throw std::logic_error(std::string(who_) + ": table '" + info_->tables[static_cast<std::size_t>(i)].name +
                           "' has no data (set_table)");
}

template <class T>
int Layer<T>::region_for(const Switch<T>& sw, T x, int motion) {
  const std::vector<T>& p = sw.points;
  const int m = static_cast<int>(p.size());
  const int r = sw.region;
  // Fast path: strictly inside the current region.
  if (m > 0 && (r == 0 || p[static_cast<std::size_t>(r - 1)] < x) && (r == m || x < p[static_cast<std::size_t>(r)]))
    return r;
  if (!(x == x)) return r;
  // Moving down: a point equal to x is above it (x leaves it downwards).
  if (motion < 0) return static_cast<int>(std::lower_bound(p.begin(), p.end(), x) - p.begin());
  const int up = static_cast<int>(std::upper_bound(p.begin(), p.end(), x) - p.begin());
  // At rest on the last knot a table is in its last segment (Table::segment).
  if (motion == 0 && sw.kind == EventKind::table && m > 0 && x == p.back()) return up - 1;
  return up;
}

template <class T>
void Layer<T>::set_region(State<T>& s, int i, int region) const {
  Switch<T>& sw = s.switches[static_cast<std::size_t>(i)];
  sw.region = region;
  if (sw.kind == EventKind::piecewise) {
    s.branches[static_cast<std::size_t>(sw.index)] = region;
  } else if (const tables::Table* t = s.tables[static_cast<std::size_t>(sw.index)].get()) {
    t->write_segment(region - 1, s.segment_data.data() + static_cast<std::size_t>(sw.index) * kTableSegmentStride);
  }
}

template <class T>
int Layer<T>::branch(const State<T>& s, int piecewise) const {
  return s.branches.at(static_cast<std::size_t>(piecewise));
}

template <class T>
int Layer<T>::segment(const State<T>& s, int table) const {
  if (table < 0 || table >= n_tables_)
    throw std::out_of_range(std::string(who_) + ": no table " + std::to_string(table));
  return s.switches[static_cast<std::size_t>(n_piecewise_ + table)].region - 1;
}

template <class T>
bool Layer<T>::accepts(int j, int crossing) const {
  return events::accepts(events_[static_cast<std::size_t>(j)].direction,
                         crossing > 0 ? events::Direction::up : events::Direction::down);
}

template <class T>
int Layer<T>::event_crossing(int j, int sign_before, T v, int direction) const {
  if (sign_before == 0 || !(v == v)) return 0;
  if ((v > T(0)) - (v < T(0)) == sign_before) return 0;
  const int c = time_crossing(sign_before, direction);
  return accepts(j, c) ? c : 0;
}

template <class T>
void Layer<T>::record_switch(State<T>& s, int i, int from, int crossing, T t) const {
  const Switch<T>& sw = s.switches[static_cast<std::size_t>(i)];
  ++s.fired;
  ++s.counts[static_cast<std::size_t>(sw.kind)];
  if (s.keep_log)
    s.log.push_back(EventRecord<T>{t, sw.kind, sw.index, crossing, log_value(sw, from), log_value(sw, sw.region)});
}

namespace {

// The kernel's inputs at a firing: its time, parameters and modes, and the
// state's branches and segments as they are now.
template <class T>
StepInputs<T> inputs_at(const State<T>& s, const FireAt<T>& at) {
  StepInputs<T> in;
  in.t = at.t_eval;
  in.params = at.params;
  in.modes = at.modes;
  Layer<T>::fill(s, in);
  return in;
}

}  // namespace

template <class T>
Fired Layer<T>::fire(State<T>& s, std::span<const Firing> firings, const FireAt<T>& at) const {
  Fired out;
  const int n_sw = n_switches();
  // Sensitivities: the jump's inputs before anything changes.
  const bool jump = info_->sensitivity.active() && s.jump.enabled && !firings.empty() && at.kernel;
  if (jump) {
    std::vector<int>& resets = s.jump.reset_events;  // reserved by jump_init: no allocation
    resets.clear();
    for (const Firing& f : firings)
      if (f.fn >= n_sw && events_[static_cast<std::size_t>(f.fn - n_sw)].assigns) resets.push_back(f.fn - n_sw);
    jump_before(*at.kernel, s.jump, at.x, inputs_at(s, at), firings.front().fn, resets);
  }
  // 1. Switches, in function order.
  bool assigns = false;
  for (const Firing& f : firings) {
    if (f.fn >= n_sw) {
      assigns = assigns || events_[static_cast<std::size_t>(f.fn - n_sw)].assigns;
      continue;
    }
    const int from = s.switches[static_cast<std::size_t>(f.fn)].region;
    set_region(s, f.fn, f.to);
    record_switch(s, f.fn, from, f.crossing, at.t_log);
    ++out.n;
  }
  // 2. Model events: every assignment value first (after the switches),
  // then the actions in order.
  if (assigns) {
    at.kernel->action_values(at.x, inputs_at(s, at), s.values.data());
  }
  for (const Firing& f : firings) {
    if (f.fn < n_sw) continue;
    const int j = f.fn - n_sw;
    if (apply_event_actions(info_->events[static_cast<std::size_t>(j)], s.values.data(), at.x, at.x_lo, at.modes,
                            &out.moved) &&
        out.stop_event < 0)
      out.stop_event = j;
    out.assigned = out.assigned || events_[static_cast<std::size_t>(j)].assigns;
    ++out.n;
    ++s.fired;
    ++s.counts[static_cast<std::size_t>(EventKind::user)];
    if (s.keep_log) s.log.push_back(EventRecord<T>{at.t_log, EventKind::user, j, f.crossing, -1, -1});
  }
  if (jump) {
    jump_after(*at.kernel, s.jump, at.x, inputs_at(s, at), out.stop_event >= 0);
  }
  return out;
}

template <class T>
bool Layer<T>::note_step(State<T>& s, const ZenoRule<T>& rule, bool cut, T h_abs, T t) {
  if (!cut) {
    s.zeno_run = 0;
    return false;
  }
  const T scale = math::fabs(t) > T(1) ? math::fabs(t) : T(1);
  const T limit = rule.step > T(0) ? rule.step : T(1024) * math::epsilon<T>() * scale;
  s.zeno_run = h_abs <= limit ? s.zeno_run + 1 : 0;
  return rule.steps > 0 && s.zeno_run >= rule.steps;
}

template <class T>
std::string Layer<T>::name(const EventRecord<T>& r) const {
  return event_record_name(*info_, r);
}

template <class T>
std::string Layer<T>::outcome(IntegratorStatus status, int stop_event) const {
  return event_outcome(*info_, status, stop_event);
}

template class Layer<double>;
template class Layer<long double>;
#ifdef TAYLORC_HAS_FLOAT128
template class Layer<__float128>;
#endif

}  // namespace taylorc::discontinuity

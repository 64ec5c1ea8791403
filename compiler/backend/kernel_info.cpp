#include "compiler/backend/kernel_info.hpp"

namespace taylorc {

namespace {

events::Direction direction(model::Direction d) {
  switch (d) {
    case model::Direction::Up: return events::Direction::up;
    case model::Direction::Down: return events::Direction::down;
    case model::Direction::Any: break;
  }
  return events::Direction::any;
}

events::FinderKind finder(model::RootFinder f) {
  switch (f) {
    case model::RootFinder::Ratio: return events::FinderKind::ratio;
    case model::RootFinder::Muller: return events::FinderKind::muller;
    case model::RootFinder::Newton: return events::FinderKind::newton;
    default: break;
  }
  return events::FinderKind::polynomial;
}

ActionInfo::Kind action_kind(model::Action::Kind k) {
  switch (k) {
    case model::Action::Kind::Stop: return ActionInfo::Kind::Stop;
    case model::Action::Kind::AssignState: return ActionInfo::Kind::AssignState;
    case model::Action::Kind::AssignMode: return ActionInfo::Kind::AssignMode;
    case model::Action::Kind::Record: break;
  }
  return ActionInfo::Kind::Record;
}

}  // namespace

KernelInfo make_kernel_info(const model::Model& m, const Decomposition& d) {
  KernelInfo info;
  info.model_name = m.name;
  info.n_states = d.n_states;
  info.n_vars = d.n_vars();
  info.n_step_vars = d.n_step_vars;
  info.state_names = d.state_names;
  info.der_var = d.der_var;
  info.output_names = d.output_names;
  info.output_var = d.output_var;
  for (const auto& p : m.params) info.params.push_back({p.name, p.offset, p.size, p.is_array});
  info.n_params = m.n_params();
  info.default_params = m.default_params();
  for (const auto& mode : m.modes) {
    info.mode_names.push_back(mode.name);
    info.default_modes.push_back(mode.initial);
  }
  for (const auto& t : m.tables) info.table_names.push_back(t.name);
  info.n_piecewise = static_cast<int>(m.piecewise.size());
  for (std::size_t i = 0; i < m.piecewise.size(); ++i)
    info.piecewise.push_back({d.piecewise_arg_var[i], m.piecewise[i].breakpoints});
  for (std::size_t i = 0; i < m.tables.size(); ++i) info.tables.push_back({m.tables[i].name, d.table_arg_var[i]});
  int value = 0;
  for (std::size_t i = 0; i < m.events.size(); ++i) {
    const model::Event& e = m.events[i];
    EventInfo ev;
    ev.name = e.name;
    ev.var = d.event_var[i];
    ev.direction = direction(e.direction);
    ev.has_finder = e.finder != model::RootFinder::Default;
    ev.finder = finder(e.finder);
    ev.scale_vars = event_scale_vars(d, ev.var);
    for (const auto& a : e.actions) ev.actions.push_back({action_kind(a.kind), a.target, a.value ? value++ : -1});
    info.events.push_back(std::move(ev));
  }
  info.n_action_values = value;
  info.sensitivity = m.sensitivity;
  return info;
}

}  // namespace taylorc

// taylorc run: integrate a model and report the final state (and a grid).
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>

#include <nlohmann/json.hpp>

#include "apps/common/number_checks.hpp"
#include "apps/taylorc/backend_choice.hpp"
#include "apps/taylorc/commands.hpp"
#include "apps/taylorc/overrides.hpp"
#include "apps/taylorc/table_options.hpp"
#include "apps/taylorc/wrt_option.hpp"
#include "runtime/integrator/taylor_integrator.hpp"
#include "runtime/sensitivity/sensitivities.hpp"

namespace taylorc::cli {

namespace {

struct RunOptions {
  std::string file;
  double t_end = 0.0;
  double tol = 1e-15;
  int order = 0;
  std::string controller = "jorba-zou";
  std::int64_t max_steps = 10'000'000;
  std::vector<std::string> sets;
  double grid = 0.0;
  std::string csv;
  bool json = false;
  bool no_gstop = false;
  std::string finder;
  std::int64_t max_events = 0;
  TableSources tables;
  BackendChoice backend;
  std::string wrt;
};

// Outputs at the integrator's current time, state, modes, branches and
// segments: the order-0 jet.
std::vector<double> outputs_at(const Kernel<double>& k, const Vector<double>& x, const StepInputs<double>& in,
                               std::vector<double>& tape) {
  const KernelInfo& info = k.info();
  tape.assign(static_cast<std::size_t>(info.n_vars), 0.0);
  for (int i = 0; i < info.n_states; ++i) tape[static_cast<std::size_t>(i)] = x[i];
  k.jet(tape.data(), 0, in);
  std::vector<double> out;
  for (int v : info.output_var) out.push_back(tape[static_cast<std::size_t>(v)]);
  // The sensitivities' jump inputs are outputs too, not the model's own.
  if (info.sensitivity.active()) out.resize(static_cast<std::size_t>(info.sensitivity.first_output));
  return out;
}

void write_csv(const std::string& path, const KernelInfo& info, const std::vector<double>& times,
               const StateMatrix<double>& states, const std::vector<std::vector<double>>& outputs) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write '" + path + "'");
  out << "t";
  for (const auto& n : info.state_names) out << ',' << n;
  const std::size_t n_outputs =
      info.sensitivity.active() ? static_cast<std::size_t>(info.sensitivity.first_output) : info.output_names.size();
  for (std::size_t i = 0; i < n_outputs; ++i) out << ',' << info.output_names[i];
  out << '\n' << std::setprecision(17);
  for (Eigen::Index r = 0; r < states.rows(); ++r) {
    out << times[static_cast<std::size_t>(r)];
    for (Eigen::Index c = 0; c < states.cols(); ++c) out << ',' << states(r, c);
    for (double o : outputs[static_cast<std::size_t>(r)]) out << ',' << o;
    out << '\n';
  }
}

events::FinderKind finder_from(const std::string& name) {
  if (name == "ratio") return events::FinderKind::ratio;
  if (name == "muller") return events::FinderKind::muller;
  if (name == "newton") return events::FinderKind::newton;
  return events::FinderKind::polynomial;
}

const char* crossing_name(int crossing) { return crossing > 0 ? "up" : crossing < 0 ? "down" : "jump"; }

int run(const RunOptions& o) {
  const int order = o.order > 0 ? o.order : automatic_order(o.tol);
  const auto kernel = load_kernel(o.file, o.backend, order, o.wrt);
  const KernelInfo& info = kernel->info();
  const RunInputs inputs = resolve_inputs(*kernel, parse_overrides(o.sets, info));
  std::vector<tables::Table> tabs = load_tables(o.tables, info);

  TaylorOptions<double> opts;
  opts.order = o.order;  // 0: the integrator's automatic order, the same as above
  opts.tol_abs = o.tol;
  opts.tol_rel = o.tol;
  opts.max_steps = o.max_steps;
  opts.controller = o.controller == "paper" ? StepControl::Paper : StepControl::JorbaZou;
  opts.events.gstop = !o.no_gstop;
  opts.events.max_events = o.max_events;
  if (!o.finder.empty()) {
    opts.events.default_finder = finder_from(o.finder);
    opts.events.force_finder = true;
  }
  TaylorIntegrator<double> ti(*kernel, opts);
  ti.set_params(std::vector<double>(inputs.params));
  ti.set_state(Eigen::Map<const Vector<double>>(inputs.state.data(), static_cast<Eigen::Index>(inputs.state.size())));
  for (std::size_t i = 0; i < tabs.size(); ++i) ti.set_table(static_cast<int>(i), std::move(tabs[i]));

  IntegratorStatus status;
  int stop_event = -1;
  std::int64_t steps = 0;
  std::vector<double> grid_times;  // --grid: for the JSON's sensitivities on the grid
  StateMatrix<double> grid_states;
  if (o.grid > 0.0) {
    std::vector<double> times;
    const double n = cli_checks::grid_points(o.t_end, o.grid, "--grid") - 1;
    for (double i = 0; i <= n; ++i) times.push_back(std::copysign(i * o.grid, o.t_end));
    if (times.back() != o.t_end) times.push_back(o.t_end);
    StateMatrix<double> states;
    std::vector<std::vector<double>> outs;
    std::vector<double> tape;
    const bool discrete = !info.events.empty() || !info.piecewise.empty() || !info.tables.empty();
    if (!discrete) {
      const GridResult<double> g = ti.propagate_grid(times);
      status = g.status;
      steps = g.n_steps;
      states = g.states;
      // No events: modes never change and there are no branches or segments.
      StepInputs<double> in = ti.step_inputs();
      for (Eigen::Index r = 0; r < states.rows(); ++r) {
        in.t = times[static_cast<std::size_t>(r)];
        outs.push_back(outputs_at(*kernel, states.row(r).transpose(), in, tape));
      }
    } else {
      // Modes, branches and segments change at events: stop at each grid
      // time, so that the outputs there see the ones in force.
      status = IntegratorStatus::Success;
      states.resize(static_cast<Eigen::Index>(times.size()), info.n_states);
      Eigen::Index rows = 0;
      for (double t : times) {
        const PropagateResult<double> r = ti.propagate_until(t);
        steps += r.n_steps;
        status = r.status;
        stop_event = r.stop_event;
        if (status != IntegratorStatus::Success) break;
        states.row(rows++) = ti.state().transpose();
        outs.push_back(outputs_at(*kernel, ti.state(), ti.step_inputs(), tape));
      }
      states.conservativeResize(rows, info.n_states);
    }
    if (!o.csv.empty()) write_csv(o.csv, info, times, states, outs);
    grid_times = times;
    grid_states = std::move(states);
  } else {
    const PropagateResult<double> r = ti.propagate_until(o.t_end);
    status = r.status;
    stop_event = r.stop_event;
    steps = r.n_steps;
  }

  std::vector<double> tape;
  const std::vector<double> outs = outputs_at(*kernel, ti.state(), ti.step_inputs(), tape);
  const std::string outcome = ti.outcome(status, stop_event);
  if (o.json) {
    nlohmann::ordered_json j;
    j["status"] = to_string(status);
    j["outcome"] = outcome;
    j["t"] = ti.time();
    j["state"] = nlohmann::ordered_json::object();
    const SensitivityInfo& sens = info.sensitivity;
    const int n_model_states = sens.active() ? sens.n_base : info.n_states;
    for (int i = 0; i < n_model_states; ++i) j["state"][info.state_names[static_cast<std::size_t>(i)]] = ti.state()[i];
    if (sens.active()) {
      // {state: {wrt: dx/dw}}; after a stop, the total derivatives (the
      // final time depends on w) and "t": {wrt: dt/dw}.
      const SensitivityMatrix<double> S = sensitivity_matrix<double>(info, ti.state());
      nlohmann::ordered_json sj = nlohmann::ordered_json::object();
      for (int i = 0; i < sens.n_base; ++i)
        for (int w = 0; w < sens.n_wrt(); ++w)
          sj[info.state_names[static_cast<std::size_t>(i)]][sens.wrt[static_cast<std::size_t>(w)]] = S(i, w);
      const auto& jump = ti.events().last_jump();
      if (status == IntegratorStatus::Stopped && jump.have_dtau)
        for (int w = 0; w < sens.n_wrt(); ++w)
          sj["t"][sens.wrt[static_cast<std::size_t>(w)]] = jump.dtau[static_cast<std::size_t>(w)];
      j["sensitivities"] = std::move(sj);
      // With --grid: [{"t": t_k, "sensitivities": {state: {wrt: dx/dw}}}, ...]
      // (S at each grid time, the jumps of the switches before it applied).
      if (grid_states.rows() > 0) {
        nlohmann::ordered_json grid = nlohmann::ordered_json::array();
        for (Eigen::Index r = 0; r < grid_states.rows(); ++r) {
          const SensitivityMatrix<double> Sr = sensitivity_matrix<double>(info, grid_states.row(r).transpose());
          nlohmann::ordered_json point, gj = nlohmann::ordered_json::object();
          for (int i = 0; i < sens.n_base; ++i)
            for (int w = 0; w < sens.n_wrt(); ++w)
              gj[info.state_names[static_cast<std::size_t>(i)]][sens.wrt[static_cast<std::size_t>(w)]] = Sr(i, w);
          point["t"] = grid_times[static_cast<std::size_t>(r)];
          point["sensitivities"] = std::move(gj);
          grid.push_back(std::move(point));
        }
        j["grid"] = std::move(grid);
      }
    }
    j["modes"] = nlohmann::ordered_json::object();
    for (std::size_t i = 0; i < info.mode_names.size(); ++i)
      j["modes"][info.mode_names[i]] = ti.modes()[static_cast<Eigen::Index>(i)];
    j["outputs"] = nlohmann::ordered_json::object();
    for (std::size_t i = 0; i < outs.size(); ++i) j["outputs"][info.output_names[i]] = outs[i];
    j["steps"] = steps;
    j["order"] = ti.order();
    // Every event and G-stop in time order; G-stops name their piecewise
    // definition or table and the branch/segment switched from and to.
    nlohmann::ordered_json events = nlohmann::ordered_json::array();
    for (const auto& e : ti.event_log()) {
      nlohmann::ordered_json x;
      x["name"] = ti.event_name(e);
      x["t"] = e.t;
      x["kind"] = to_string(e.kind);
      x["direction"] = crossing_name(e.crossing);
      if (e.kind != EventKind::user) {
        x["from"] = e.from;
        x["to"] = e.to;
      }
      events.push_back(std::move(x));
    }
    j["events"] = std::move(events);
    j["gstops"] = {{"piecewise", ti.gstop_count(EventKind::piecewise)}, {"table", ti.gstop_count(EventKind::table)}};
    std::cout << j.dump() << '\n';
  } else {
    std::cout << std::setprecision(17) << "model " << info.model_name << ": " << to_string(status)
              << " at t = " << ti.time() << " after " << steps << " steps (order " << ti.order() << ")";
    if (status == IntegratorStatus::Stopped) std::cout << ", outcome " << outcome;
    std::cout << "\n";
    for (int i = 0; i < info.n_states; ++i)
      std::cout << "  " << info.state_names[static_cast<std::size_t>(i)] << " = " << ti.state()[i] << "\n";
    for (std::size_t i = 0; i < info.mode_names.size(); ++i)
      std::cout << "  mode " << info.mode_names[i] << " = " << ti.modes()[static_cast<Eigen::Index>(i)] << "\n";
    for (std::size_t i = 0; i < outs.size(); ++i) std::cout << "  " << info.output_names[i] << " = " << outs[i] << "\n";
    if (!info.events.empty()) {
      std::vector<int> count(info.events.size(), 0);
      for (const auto& e : ti.event_log())
        if (e.kind == EventKind::user) ++count[static_cast<std::size_t>(e.index)];
      std::cout << "  events:";
      for (std::size_t i = 0; i < count.size(); ++i) std::cout << ' ' << info.events[i].name << ' ' << count[i];
      std::cout << "\n";
    }
    if (!info.piecewise.empty() || !info.tables.empty())
      std::cout << "  gstops: piecewise " << ti.gstop_count(EventKind::piecewise) << " table "
                << ti.gstop_count(EventKind::table) << (o.no_gstop ? " (--no-gstop)" : "") << "\n";
  }
  return status == IntegratorStatus::Success || status == IntegratorStatus::Stopped ? 0 : 3;
}

}  // namespace

void add_run_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("run", "integrate a model from t = 0 to --t-end");
  auto o = std::make_shared<RunOptions>();
  cmd->add_option("FILE", o->file, "model file (.ode)")->required();
  cmd->add_option("--t-end", o->t_end, "final time (may be negative)")->required()->check(cli_checks::finite());
  cmd->add_option("--tol", o->tol, "relative and absolute tolerance")
      ->check(cli_checks::tolerance())
      ->capture_default_str();
  cmd->add_option("--order", o->order, "Taylor order (0: automatic)")->check(CLI::Range(0, 200))->capture_default_str();
  cmd->add_option("--controller", o->controller, "step-size controller")
      ->check(CLI::IsMember({"jorba-zou", "paper"}))
      ->capture_default_str();
  cmd->add_option("--max-steps", o->max_steps, "step limit (0: none)")
      ->check(cli_checks::non_negative())
      ->capture_default_str();
  cmd->add_option("--set", o->sets, "NAME=VALUE: a parameter (NAME[i]=V, or ARRAY=v0,v1,..) or initial state");
  cmd->add_option("--grid", o->grid, "output spacing DT for --csv")->check(cli_checks::positive());
  cmd->add_option("--csv", o->csv, "write t, states and outputs on the --grid to this file");
  cmd->add_flag("--json", o->json,
                "print the final report as JSON (with outcome, modes, the events and G-stops in time order, "
                "and G-stop counts)");
  add_table_options(*cmd, o->tables);
  cmd->add_flag("--no-gstop", o->no_gstop,
                "no G-stop at piecewise breakpoints and table knots: branches and segments chosen at each "
                "step's start and held over the step (for comparison)");
  cmd->add_option("--finder", o->finder, "root finder for every event, overriding `using`")
      ->check(CLI::IsMember({"poly", "ratio", "muller", "newton"}));
  cmd->add_option("--max-events", o->max_events, "event limit (0: none)")
      ->check(cli_checks::non_negative())
      ->capture_default_str();
  add_backend_options(*cmd, o->backend);
  add_wrt_option(*cmd, o->wrt);
  cmd->callback([o] {
    if (!o->csv.empty() && o->grid <= 0.0) throw std::invalid_argument("--csv needs --grid DT");
    if (o->grid > 0.0) cli_checks::grid_points(o->t_end, o->grid, "--grid");  // before the kernel is built
    const int rc = run(*o);
    if (rc != 0) throw ExitStatus{rc};
  });
}

}  // namespace taylorc::cli

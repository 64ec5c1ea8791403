// taylorc run: integrate a model and report the final state (and a grid).
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>

#include <nlohmann/json.hpp>

#include "apps/taylorc/backend_choice.hpp"
#include "apps/taylorc/commands.hpp"
#include "apps/taylorc/overrides.hpp"
#include "runtime/integrator/taylor_integrator.hpp"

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
  BackendChoice backend;
};

// Outputs at a state: the order-0 jet.
std::vector<double> outputs_at(const Kernel<double>& k, double t, const Vector<double>& x, const Vector<double>& p,
                               const Vector<double>& modes, std::vector<double>& tape) {
  const KernelInfo& info = k.info();
  tape.assign(static_cast<std::size_t>(info.n_vars), 0.0);
  for (int i = 0; i < info.n_states; ++i) tape[static_cast<std::size_t>(i)] = x[i];
  StepInputs<double> in;
  in.t = t;
  in.params = p.data();
  in.modes = modes.data();
  k.jet(tape.data(), 0, in);
  std::vector<double> out;
  for (int v : info.output_var) out.push_back(tape[static_cast<std::size_t>(v)]);
  return out;
}

void write_csv(const std::string& path, const KernelInfo& info, const std::vector<double>& times,
               const StateMatrix<double>& states, const std::vector<std::vector<double>>& outputs) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write '" + path + "'");
  out << "t";
  for (const auto& n : info.state_names) out << ',' << n;
  for (const auto& n : info.output_names) out << ',' << n;
  out << '\n' << std::setprecision(17);
  for (Eigen::Index r = 0; r < states.rows(); ++r) {
    out << times[static_cast<std::size_t>(r)];
    for (Eigen::Index c = 0; c < states.cols(); ++c) out << ',' << states(r, c);
    for (double o : outputs[static_cast<std::size_t>(r)]) out << ',' << o;
    out << '\n';
  }
}

int run(const RunOptions& o) {
  const int order = o.order > 0 ? o.order : automatic_order(o.tol);
  const auto kernel = load_kernel(o.file, o.backend, order);
  const KernelInfo& info = kernel->info();
  const RunInputs inputs = resolve_inputs(*kernel, parse_overrides(o.sets, info));

  TaylorOptions<double> opts;
  opts.order = o.order;  // 0: the integrator's automatic order, the same as above
  opts.tol_abs = o.tol;
  opts.tol_rel = o.tol;
  opts.max_steps = o.max_steps;
  opts.controller = o.controller == "paper" ? StepControl::Paper : StepControl::JorbaZou;
  TaylorIntegrator<double> ti(*kernel, opts);
  ti.set_params(std::vector<double>(inputs.params));
  ti.set_state(Eigen::Map<const Vector<double>>(inputs.state.data(), static_cast<Eigen::Index>(inputs.state.size())));

  IntegratorStatus status;
  std::int64_t steps = 0;
  if (o.grid > 0.0) {
    std::vector<double> times;
    const double n = std::floor(std::fabs(o.t_end) / o.grid + 1e-9);
    if (n > 1e8) throw std::invalid_argument("--grid: more than 1e8 output points");
    for (double i = 0; i <= n; ++i) times.push_back(std::copysign(i * o.grid, o.t_end));
    if (times.back() != o.t_end) times.push_back(o.t_end);
    const GridResult<double> g = ti.propagate_grid(times);
    status = g.status;
    steps = g.n_steps;
    if (!o.csv.empty()) {
      std::vector<double> tape;
      std::vector<std::vector<double>> outs;
      for (Eigen::Index r = 0; r < g.states.rows(); ++r)
        outs.push_back(outputs_at(*kernel, times[static_cast<std::size_t>(r)], g.states.row(r).transpose(),
                                  ti.params(), ti.modes(), tape));
      write_csv(o.csv, info, times, g.states, outs);
    }
  } else {
    const PropagateResult<double> r = ti.propagate_until(o.t_end);
    status = r.status;
    steps = r.n_steps;
  }

  std::vector<double> tape;
  const std::vector<double> outs = outputs_at(*kernel, ti.time(), ti.state(), ti.params(), ti.modes(), tape);
  if (o.json) {
    nlohmann::ordered_json j;
    j["status"] = to_string(status);
    j["t"] = ti.time();
    j["state"] = nlohmann::ordered_json::object();
    for (int i = 0; i < info.n_states; ++i) j["state"][info.state_names[static_cast<std::size_t>(i)]] = ti.state()[i];
    j["outputs"] = nlohmann::ordered_json::object();
    for (std::size_t i = 0; i < outs.size(); ++i) j["outputs"][info.output_names[i]] = outs[i];
    j["steps"] = steps;
    j["order"] = ti.order();
    std::cout << j.dump() << '\n';
  } else {
    std::cout << std::setprecision(17) << "model " << info.model_name << ": " << to_string(status) << " at t = "
              << ti.time() << " after " << steps << " steps (order " << ti.order() << ")\n";
    for (int i = 0; i < info.n_states; ++i)
      std::cout << "  " << info.state_names[static_cast<std::size_t>(i)] << " = " << ti.state()[i] << "\n";
    for (std::size_t i = 0; i < outs.size(); ++i) std::cout << "  " << info.output_names[i] << " = " << outs[i] << "\n";
  }
  return status == IntegratorStatus::Success ? 0 : 3;
}

}  // namespace

void add_run_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("run", "integrate a model from t = 0 to --t-end");
  auto o = std::make_shared<RunOptions>();
  cmd->add_option("FILE", o->file, "model file (.ode)")->required();
  cmd->add_option("--t-end", o->t_end, "final time (may be negative)")->required();
  cmd->add_option("--tol", o->tol, "relative and absolute tolerance")->check(CLI::PositiveNumber)->capture_default_str();
  cmd->add_option("--order", o->order, "Taylor order (0: automatic)")->check(CLI::Range(0, 200))->capture_default_str();
  cmd->add_option("--controller", o->controller, "step-size controller")
      ->check(CLI::IsMember({"jorba-zou", "paper"}))
      ->capture_default_str();
  cmd->add_option("--max-steps", o->max_steps, "step limit (0: none)")->capture_default_str();
  cmd->add_option("--set", o->sets, "NAME=VALUE: a parameter (NAME[i]=V, or ARRAY=v0,v1,..) or initial state");
  cmd->add_option("--grid", o->grid, "output spacing DT for --csv")->check(CLI::PositiveNumber);
  cmd->add_option("--csv", o->csv, "write t, states and outputs on the --grid to this file");
  cmd->add_flag("--json", o->json, "print the final report as JSON");
  add_backend_options(*cmd, o->backend);
  cmd->callback([o] {
    if (!o->csv.empty() && o->grid <= 0.0) throw std::invalid_argument("--csv needs --grid DT");
    const int rc = run(*o);
    if (rc != 0) throw ExitStatus{rc};
  });
}

}  // namespace taylorc::cli

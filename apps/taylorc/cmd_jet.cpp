// taylorc jet: the Taylor coefficients of states and outputs at one point.
#include <iomanip>
#include <iostream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "apps/common/number_checks.hpp"
#include "apps/taylorc/backend_choice.hpp"
#include "apps/taylorc/commands.hpp"
#include "apps/taylorc/overrides.hpp"

namespace taylorc::cli {

namespace {

struct JetOptions {
  std::string file;
  int order = 10;
  double time = 0.0;
  std::vector<std::string> sets;
  bool json = false;
  BackendChoice backend;
};

void run_jet(const JetOptions& o) {
  const auto kernel = load_kernel(o.file, o.backend, o.order);
  const KernelInfo& info = kernel->info();
  // A kernel call needs the branch of every piecewise definition and the
  // segment of every table in force, which only an integrator chooses.
  if (!info.piecewise.empty() || !info.tables.empty())
    throw std::invalid_argument("jet: models with piecewise definitions or tables are not supported (use run)");
  const RunInputs inputs = resolve_inputs(*kernel, parse_overrides(o.sets, info));

  const int stride = o.order + 1;
  std::vector<double> tape(static_cast<std::size_t>(info.n_vars * stride));
  for (int i = 0; i < info.n_states; ++i)
    tape[static_cast<std::size_t>(i * stride)] = inputs.state[static_cast<std::size_t>(i)];
  std::vector<double> modes = info.default_modes;
  StepInputs<double> in;
  in.t = o.time;
  in.params = inputs.params.data();
  in.modes = modes.data();
  kernel->jet(tape.data(), o.order, in);

  auto row = [&](int v) { return std::vector<double>(tape.begin() + v * stride, tape.begin() + (v + 1) * stride); };
  nlohmann::ordered_json states = nlohmann::ordered_json::object();
  nlohmann::ordered_json outputs = nlohmann::ordered_json::object();
  for (int i = 0; i < info.n_states; ++i) states[info.state_names[static_cast<std::size_t>(i)]] = row(i);
  for (std::size_t i = 0; i < info.output_names.size(); ++i) outputs[info.output_names[i]] = row(info.output_var[i]);
  if (o.json) {
    nlohmann::ordered_json j;
    j["order"] = o.order;
    j["t"] = o.time;
    j["jet"] = states;
    j["outputs"] = outputs;
    std::cout << j.dump() << '\n';
    return;
  }
  std::cout << "Taylor coefficients (normalised, x^(k)/k!) of model " << info.model_name << " at t = " << o.time
            << "\n";
  std::cout << std::setprecision(17);
  for (auto* group : {&states, &outputs})
    for (const auto& [name, coeffs] : group->items()) {
      std::cout << name << ":\n";
      for (std::size_t k = 0; k < coeffs.size(); ++k)
        std::cout << "  [" << k << "] " << coeffs[k].get<double>() << "\n";
    }
}

}  // namespace

void add_jet_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("jet", "Taylor coefficients of states and outputs at one point");
  auto o = std::make_shared<JetOptions>();
  cmd->add_option("FILE", o->file, "model file (.ode)")->required();
  cmd->add_option("--order", o->order, "highest order K")->check(CLI::Range(0, 1000))->capture_default_str();
  cmd->add_option("--time", o->time, "time t of the expansion point")
      ->check(cli_checks::finite())
      ->capture_default_str();
  cmd->add_option("--set", o->sets, "NAME=VALUE: a parameter (NAME[i]=V, or ARRAY=v0,v1,..) or initial state");
  cmd->add_flag("--json", o->json, "print JSON");
  add_backend_options(*cmd, o->backend);
  cmd->callback([o] { run_jet(*o); });
}

}  // namespace taylorc::cli

#include "compiler/sensitivity/augment.hpp"

#include <algorithm>
#include <unordered_set>

#include "compiler/sensitivity/differentiate.hpp"

namespace taylorc::sensitivity {

using model::ExprPtr;

namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t") - b + 1);
}

const char* kWhat =
    "sensitivities are taken with respect to states (their initial values), params and table knot values T[k]";

void add_param(const model::Param& p, int element, std::vector<Wrt>& out) {
  if (element < 0) {
    for (int i = 0; i < p.size; ++i) add_param(p, i, out);
    return;
  }
  if (element >= p.size)
    throw RequestError("'" + p.name + "[" + std::to_string(element) + "]' is out of range (" + p.name + " has " +
                       std::to_string(p.size) + " elements)");
  out.push_back({p.is_array ? p.name + "[" + std::to_string(element) + "]" : p.name, false, p.offset + element});
}

void resolve_one(const model::Model& m, const std::string& written, std::vector<Wrt>& out) {
  std::string name = written;
  int element = -1;
  if (const auto open = name.find('['); open != std::string::npos) {
    if (name.back() != ']') throw RequestError("'" + written + "': expecting NAME or NAME[INDEX]");
    const std::string digits = name.substr(open + 1, name.size() - open - 2);
    if (digits.empty() || digits.size() > 9 || !std::all_of(digits.begin(), digits.end(), ::isdigit))
      throw RequestError("'" + written + "': the index must be a non-negative integer");
    element = std::stoi(digits);
    name = trim(name.substr(0, open));
  }
  for (std::size_t i = 0; i < m.states.size(); ++i)
    if (m.states[i].name == name) {
      if (element >= 0) throw RequestError("'" + written + "': state '" + name + "' is not an array");
      out.push_back({name, true, static_cast<int>(i)});
      return;
    }
  for (const auto& p : m.params)
    if (p.name == name) {
      if (element >= 0 && !p.is_array) throw RequestError("'" + written + "': param '" + name + "' is not an array");
      add_param(p, element, out);
      return;
    }
  const auto reject = [&](const std::string& kind, const std::string& why) {
    throw RequestError("'" + name + "' is " + kind + why + "; " + kWhat);
  };
  for (const auto& [n, kind] : m.folded_names)
    if (n == name)
      reject(kind,
             kind == "a const" ? " (folded at compile time: declare it a param)" : " (an expression, not an input)");
  for (const auto& mode : m.modes)
    if (mode.name == name) reject("a mode", " (discrete)");
  for (const auto& o : m.outputs)
    if (o.name == name) reject("an output", "");
  for (std::size_t t = 0; t < m.tables.size(); ++t)
    if (m.tables[t].name == name) {
      if (element < 0) reject("a table", " (its knot values are T[0], T[1], ...)");
      out.push_back({name + "[" + std::to_string(element) + "]", false, element, static_cast<int>(t)});
      return;
    }
  if (name == "t") reject("the time", "");
  throw RequestError("unknown name '" + name + "' in model " + m.name + "; " + kWhat);
}

// Each table's argument, from its first use (every use has the same one).
std::vector<ExprPtr> table_arguments(const model::Model& m) {
  std::vector<ExprPtr> args(m.tables.size());
  std::vector<const model::Expr*> stack;
  std::unordered_set<const model::Expr*> seen;
  const auto root = [&](const ExprPtr& e) {
    if (e) stack.push_back(e.get());
  };
  for (const auto& s : m.states) root(s.der);
  for (const auto& pw : m.piecewise) root(pw.argument);
  while (!stack.empty()) {
    const model::Expr* e = stack.back();
    stack.pop_back();
    if (!seen.insert(e).second) continue;
    if (e->kind == model::Expr::Kind::Table && !args.at(static_cast<std::size_t>(e->index)))
      args[static_cast<std::size_t>(e->index)] = e->args.at(0);
    if (e->kind == model::Expr::Kind::Piecewise)
      for (const auto& b : m.piecewise.at(static_cast<std::size_t>(e->index)).branches) root(b);
    for (const auto& a : e->args) root(a);
  }
  return args;
}

}  // namespace

std::string knot_table_name(const std::string& table, int knot) {
  return "d(" + table + ")/d(" + table + "[" + std::to_string(knot) + "])";
}

std::vector<std::string> split_list(const std::string& list) {
  std::vector<std::string> out;
  std::size_t start = 0;
  // Commas inside brackets are not separators (w[1] has none, but be exact).
  while (start <= list.size()) {
    const std::size_t comma = list.find(',', start);
    const std::string item = trim(list.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    if (item.empty()) throw RequestError("empty name in the list '" + list + "'");
    out.push_back(item);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

std::vector<Wrt> resolve(const model::Model& m, const std::vector<std::string>& names) {
  std::vector<Wrt> out;
  for (const auto& n : names) resolve_one(m, trim(n), out);
  std::unordered_set<std::string> seen;
  for (const auto& w : out)
    if (!seen.insert(w.name).second) throw RequestError("'" + w.name + "' is requested twice");
  return out;
}

model::Model augment(const model::Model& m, const std::vector<std::string>& names) { return augment(m, names, {}); }

model::Model augment(const model::Model& m, const std::vector<std::string>& names,
                     const std::vector<std::string>& outputs) {
  if (names.empty()) {
    if (!outputs.empty()) throw RequestError("output sensitivities need a --wrt list");
    return m;
  }
  if (m.sensitivity.active()) throw RequestError("the model has sensitivities already");
  const std::vector<Wrt> wrt = resolve(m, names);
  const int n = static_cast<int>(m.states.size());
  const int nw = static_cast<int>(wrt.size());
  model::Model a = m;
  a.sensitivity.n_base = n;
  for (const auto& w : wrt) a.sensitivity.wrt.push_back(w.name);

  // One differentiator per direction w_j (seeds: S_kj, and 1 for its
  // param or the knot-value table T_y for a table's knot value), and one
  // along the flow (x_k' = f_k, t' = 1) for gdot, hdot.
  std::vector<ExprPtr> table_args = table_arguments(m);
  std::vector<Differentiator> d;
  for (int j = 0; j < nw; ++j) {
    const Wrt& w = wrt[static_cast<std::size_t>(j)];
    Seed seed;
    for (int k = 0; k < n; ++k) seed.states.push_back(build::state(a.sensitivity.state(k, j)));
    seed.params.assign(static_cast<std::size_t>(m.n_params()), nullptr);
    if (w.table >= 0) {
      const model::Table& t = m.tables[static_cast<std::size_t>(w.table)];
      seed.table_nodes.assign(m.tables.size(), -1);
      seed.table_nodes[static_cast<std::size_t>(w.table)] = static_cast<int>(a.tables.size());
      a.tables.push_back({knot_table_name(t.name, w.index), t.loc});
      table_args.push_back(table_args[static_cast<std::size_t>(w.table)]);  // T_y switches where T does
    } else if (!w.is_state) {
      seed.params[static_cast<std::size_t>(w.index)] = build::constant(1.0);
    }
    d.emplace_back(m, std::move(seed));
  }
  Seed flow_seed;
  for (const auto& s : m.states) flow_seed.states.push_back(s.der);
  flow_seed.params.assign(static_cast<std::size_t>(m.n_params()), nullptr);
  flow_seed.time = build::constant(1.0);
  Differentiator flow(m, std::move(flow_seed));

  for (int i = 0; i < n; ++i) {
    const model::State& s = m.states[static_cast<std::size_t>(i)];
    for (int j = 0; j < nw; ++j) {
      const Wrt& w = wrt[static_cast<std::size_t>(j)];
      model::State sij;
      sij.name = "d(" + s.name + ")/d(" + w.name + ")";
      sij.loc = s.loc;
      // The initial value depends on params only: its derivative in a
      // param's direction; the unit vector for a state's initial value.
      sij.initial = w.is_state ? build::constant(w.index == i ? 1.0 : 0.0)
                               : d[static_cast<std::size_t>(j)].derivative_or_zero(s.initial);
      sij.der = d[static_cast<std::size_t>(j)].derivative_or_zero(s.der);
      a.states.push_back(std::move(sij));
    }
  }

  // The jump's inputs, per switching function: D_j g and gdot.
  a.sensitivity.first_output = static_cast<int>(a.outputs.size());
  std::vector<ExprPtr> functions;
  for (const auto& pw : m.piecewise) functions.push_back(pw.argument);
  for (const auto& arg : table_args) functions.push_back(arg ? arg : build::constant(0.0));
  for (const auto& ev : m.events) functions.push_back(ev.function);
  for (std::size_t f = 0; f < functions.size(); ++f) {
    const std::string tag = std::to_string(f);
    for (int j = 0; j < nw; ++j)
      a.outputs.push_back({"__dg" + tag + "/d(" + wrt[static_cast<std::size_t>(j)].name + ")",
                           d[static_cast<std::size_t>(j)].derivative_or_zero(functions[f]),
                           {}});
    a.outputs.push_back({"__dg" + tag + "/dt", flow.derivative_or_zero(functions[f]), {}});
  }
  // Resets x_i = h: S_ij = D_j h at the event (the jump adds the rest), and
  // hdot = h_x f + h_t before it.
  a.sensitivity.resets.resize(m.events.size());
  for (std::size_t e = 0; e < m.events.size(); ++e) {
    auto& actions = a.events[e].actions;
    for (const auto& act : m.events[e].actions) {
      if (act.kind != model::Action::Kind::AssignState) continue;
      for (int j = 0; j < nw; ++j) {
        model::Action s = act;
        s.target = a.sensitivity.state(act.target, j);
        s.value = d[static_cast<std::size_t>(j)].derivative_or_zero(act.value);
        actions.push_back(std::move(s));
      }
      a.sensitivity.resets[e].push_back({act.target, static_cast<int>(a.outputs.size())});
      a.outputs.push_back({"__dh" + std::to_string(e) + "/dt", flow.derivative_or_zero(act.value), act.loc});
    }
  }
  for (const auto& name : outputs) {
    const auto it =
        std::find_if(m.outputs.begin(), m.outputs.end(), [&](const model::Output& o) { return o.name == name; });
    if (it == m.outputs.end()) throw RequestError("unknown output '" + name + "' in model " + m.name);
    for (int j = 0; j < nw; ++j)
      a.outputs.push_back({"d(" + name + ")/d(" + wrt[static_cast<std::size_t>(j)].name + ")",
                           d[static_cast<std::size_t>(j)].derivative_or_zero(it->expr), it->loc});
  }
  return a;
}

}  // namespace taylorc::sensitivity

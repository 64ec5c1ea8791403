#include "compiler/backend/cpp/emit_cpp.hpp"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <sstream>

#include "compiler/backend/cpp/straight_line.hpp"
#include "compiler/backend/kernel_info.hpp"

namespace taylorc {

namespace {

std::string literal(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  std::string s = buf;
  if (s.find_first_of(".einn") == std::string::npos) s += ".0";
  return "T(" + s + ")";
}

std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

// Prints one decomposition as the body of a jet function.
class BodyPrinter {
 public:
  explicit BodyPrinter(const Decomposition& d) : d_(d) {}

  std::string row_name(int v) const {
    return v < d_.n_states ? "x_" + cpp_identifier(d_.state_names[static_cast<std::size_t>(v)])
                           : "u" + std::to_string(v);
  }

  std::string scalar(const Scalar& s) const {
    switch (s.kind) {
      case Scalar::Kind::Const: return s.reciprocal ? "(T(1) / " + literal(s.value) + ")" : literal(s.value);
      case Scalar::Kind::Param: return "in.params[" + std::to_string(s.index) + "]";
      case Scalar::Kind::Mode: return "in.modes[" + std::to_string(s.index) + "]";
      case Scalar::Kind::TableSegment: return "in.table_segments[" + std::to_string(s.index) + "]";
    }
    return "T(0)";
  }

  std::string statement(int v) const {
    const AuxVar& a = d_.var(v);
    auto arg = [&](std::size_t i) { return row_name(a.args[i]); };
    const std::string w = row_name(v);
    const std::string lhs = w + "[k] = ";
    switch (a.op) {
      case AuxOp::Time: return lhs + "rec::time(in.t, k);";
      case AuxOp::FromScalar: return lhs + "rec::from_scalar(" + scalar(a.scalar) + ", k);";
      case AuxOp::Add: return lhs + "rec::add(" + arg(0) + ", " + arg(1) + ", k);";
      case AuxOp::AddScalar: return lhs + "rec::add_scalar(" + arg(0) + ", " + scalar(a.scalar) + ", k);";
      case AuxOp::Sub: return lhs + "rec::sub(" + arg(0) + ", " + arg(1) + ", k);";
      case AuxOp::SubScalar: return lhs + "rec::sub_scalar(" + arg(0) + ", " + scalar(a.scalar) + ", k);";
      case AuxOp::ScalarSub: return lhs + "rec::scalar_sub(" + scalar(a.scalar) + ", " + arg(0) + ", k);";
      case AuxOp::Neg: return lhs + "rec::neg(" + arg(0) + ", k);";
      case AuxOp::Mul: return lhs + "rec::mul(" + arg(0) + ", " + arg(1) + ", k);";
      case AuxOp::Scale: return lhs + "rec::scale(" + arg(0) + ", " + arg(1) + ", k);";
      case AuxOp::MulScalar: return lhs + "rec::mul_scalar(" + arg(0) + ", " + scalar(a.scalar) + ", k);";
      case AuxOp::Div: return lhs + "rec::div(" + arg(0) + ", " + arg(1) + ", " + w + ", k);";
      case AuxOp::DivScalar: return lhs + "rec::div_scalar(" + arg(0) + ", " + scalar(a.scalar) + ", k);";
      case AuxOp::ScalarDiv: return lhs + "rec::scalar_div(" + scalar(a.scalar) + ", " + arg(0) + ", " + w + ", k);";
      case AuxOp::Square: return lhs + "rec::square(" + arg(0) + ", k);";
      case AuxOp::Pow: return lhs + "rec::pow(" + arg(0) + ", " + literal(a.exponent) + ", " + w + ", k);";
      case AuxOp::Sqrt: return lhs + "rec::sqrt(" + arg(0) + ", " + w + ", k);";
      case AuxOp::Exp: return lhs + "rec::exp(" + arg(0) + ", " + w + ", k);";
      case AuxOp::Log: return lhs + "rec::log(" + arg(0) + ", " + w + ", k);";
      case AuxOp::Sin: return "rec::sin_cos(" + arg(0) + ", " + w + ", " + row_name(a.partner) + ", k);";
      case AuxOp::Sinh: return "rec::sinh_cosh(" + arg(0) + ", " + w + ", " + row_name(a.partner) + ", k);";
      case AuxOp::Cos:
      case AuxOp::Cosh: return "";
      case AuxOp::Asin: return lhs + "rec::asin(" + arg(0) + ", " + arg(1) + ", " + w + ", k);";
      case AuxOp::Acos: return lhs + "rec::acos(" + arg(0) + ", " + arg(1) + ", " + w + ", k);";
      case AuxOp::Atan: return lhs + "rec::atan(" + arg(0) + ", " + arg(1) + ", " + w + ", k);";
      case AuxOp::Atan2: return lhs + "rec::atan2(" + arg(0) + ", " + arg(1) + ", " + arg(2) + ", " + w + ", k);";
      case AuxOp::AngleWrap: return lhs + "rec::angle_wrap(" + arg(0) + ", k);";
      case AuxOp::LinComb: return lin_comb(a, lhs);
      case AuxOp::Select: {
        std::string s = "switch (in.branches[" + std::to_string(a.index) + "]) {";
        for (std::size_t i = 0; i < a.args.size(); ++i)
          s += (i + 1 < a.args.size() ? " case " + std::to_string(i) + ": " : " default: ") + lhs + arg(i) +
               "[k]; break;";
        return s + " }";
      }
    }
    return "";
  }

  // The terms left to right, as the interpreter adds them (scalar terms at
  // order 0 only): one expression, no loop, no call.
  std::string lin_comb(const AuxVar& a, const std::string& lhs) const {
    auto sum = [&](bool order_zero) {
      return cpp_lin_comb(
          a, order_zero, [&](int v) { return row_name(v) + "[k]"; }, [&](const Scalar& sc) { return scalar(sc); });
    };
    bool scalars = false;
    for (const LinTerm& t : a.terms) scalars = scalars || t.var < 0;
    if (!scalars) return lhs + sum(false) + ";";
    return lhs + "k == 0 ? " + sum(true) + " : " + sum(false) + ";";
  }

  // The body of jet_loop<T>: one lambda per order k, called in a loop.
  void print_jet(std::ostringstream& o) const {
    const char* in1 = "    ";
    print_row_pointers(o, in1);
    o << in1 << "auto step_rows = [&](int k) {\n";
    print_rows(o, in1, d_.n_states, d_.n_step_vars);
    if (d_.n_states > 0) {
      o << in1 << "  if (k == order) return;\n" << in1 << "  // Eq. 21: (x)_{k+1} = (f)_k / (k + 1)\n";
      for (int i = 0; i < d_.n_states; ++i)
        o << in1 << "  " << row_name(i) << "[k + 1] = " << row_name(d_.der_var[static_cast<std::size_t>(i)])
          << "[k] / T(k + 1);\n";
    }
    o << in1 << "};\n";
    print_order_loop(o, "step_rows");
    if (d_.n_step_vars < d_.n_vars()) {
      o << in1 << "// Rows only the outputs need: nothing depends on them, all orders at once.\n"
        << in1 << "if (in.skip_outputs) return;\n"
        << in1 << "auto output_rows = [&](int k) {\n";
      print_rows(o, in1, d_.n_step_vars, d_.n_vars());
      o << in1 << "};\n";
      print_order_loop(o, "output_rows");
    }
  }

  // Model::jet_fixed_<order> (double): straight-line code, in one function
  // for small models, else split by order (see print_straight_line_functions).
  void print_fixed_jet(std::ostringstream& o, int order) const {
    GenericRowText text;
    text.statement = [this](int v) { return statement(v); };
    text.row_name = [this](int v) { return row_name(v); };
    text.scalar = [this](const Scalar& s) { return scalar(s); };
    text.literal = literal;
    const std::string name = "jet_fixed_" + std::to_string(order);
    const std::string signature = "(double* __restrict tape, const StepInputs<double>& in)";
    o << "// The jet at order " << order << ", straight-line (every coefficient a local, sums expanded).\n";
    if (d_.n_vars() < kSplitRows) {
      o << "void Model::" << name << signature << " {\n  using T = double;\n";
      print_straight_line_jet(o, d_, order, text, "  ");
      o << "}\n\n";
      return;
    }
    o << "namespace {\n";
    const bool big = static_cast<long>(d_.n_vars()) * (order + 1) * (order + 1) > kLoopSumsCells;
    print_straight_line_functions(o, d_, order, text, name + "_split", big ? kLoopTerms : 0);
    o << "}  // namespace\n\nvoid Model::" << name << signature << " { " << name << "_split(tape, in); }\n\n";
  }

  // From this many rows on the straight-line jet is split by order: HORUS
  // (375 rows) at order 13 took GCC 72 s in one function.
  static constexpr int kSplitRows = 100;
  // Split jets of more than this many rows x (order + 1)^2 print their sums
  // of kLoopTerms or more terms as loops (print_straight_line_functions'
  // loop_terms). With unfused sums HORUS's expanded orders 15 and 18 were 470
  // and 660 KiB, beyond the L2 of the machine that measured them, and slower
  // than loops ("kcpp" in docs/benchmarks.md); with fused sums they are 346
  // and 478 KB, as small as the loops, and 1.3-1.4x faster per flight on a
  // 1 MB L2 ("khigh"), so only bigger jets (HORUS beyond order ~24) loop.
  static constexpr long kLoopSumsCells = 200000;
  static constexpr int kLoopTerms = 4;

  // An order-0 program (initial values, event actions): no state recurrence.
  void print_order0(std::ostringstream& o, const char* indent) const {
    o << indent << "const int order = 0;\n";
    print_row_pointers(o, indent);
    o << indent << "{\n" << indent << "  const int k = 0;\n";
    print_rows(o, indent, d_.n_states, d_.n_vars());
    o << indent << "}\n";
  }

 private:
  void print_row_pointers(std::ostringstream& o, const char* indent) const {
    o << indent << "const int s = order + 1;\n";
    for (int v = 0; v < d_.n_vars(); ++v) {
      o << indent << "[[maybe_unused]] T* const " << row_name(v) << " = tape + " << v << " * s;";
      if (v < d_.n_states) o << "  // state " << d_.state_names[static_cast<std::size_t>(v)];
      o << "\n";
    }
  }

  static void print_order_loop(std::ostringstream& o, const char* body) {
    o << "    for (int k = 0; k <= order; ++k) " << body << "(k);\n";
  }

  void print_rows(std::ostringstream& o, const char* indent, int first, int last) const {
    for (int v = first; v < last; ++v) {
      const std::string st = statement(v);
      if (st.empty()) {
        o << indent << "  // " << row_name(v) << " = " << d_.var(v).text << " (with its pair)\n";
        continue;
      }
      const AuxVar& a = d_.var(v);
      // Rows only one piecewise branch needs run only while it is active.
      const std::string guard =
          a.guard < 0 ? ""
                      : "if (in.branches[" + std::to_string(a.guard) + "] == " + std::to_string(a.guard_branch) + ") ";
      o << indent << "  " << guard << st << "  // " << a.text << "\n";
    }
  }

 private:
  const Decomposition& d_;
};

template <class V>
std::string list(const std::vector<V>& v, std::string (*f)(const V&)) {
  std::string out = "{";
  for (std::size_t i = 0; i < v.size(); ++i) out += (i ? ", " : "") + f(v[i]);
  return out + "}";
}
std::string int_text(const int& i) { return std::to_string(i); }
std::string double_text(const double& d) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", d);
  return buf;
}
std::string string_text(const std::string& s) { return quoted(s); }

const char* direction_name(events::Direction d) {
  switch (d) {
    case events::Direction::up: return "up";
    case events::Direction::down: return "down";
    case events::Direction::any: break;
  }
  return "any";
}

const char* action_name(ActionInfo::Kind k) {
  switch (k) {
    case ActionInfo::Kind::Stop: return "Stop";
    case ActionInfo::Kind::Record: return "Record";
    case ActionInfo::Kind::AssignState: return "AssignState";
    case ActionInfo::Kind::AssignMode: return "AssignMode";
  }
  return "Record";
}

// An order-0 program (initial values, event actions) as straight-line code:
// a local tape, the body at order 0, then `target[i]` = each output.
void print_order0_program(std::ostringstream& o, const Decomposition& d, const char* target) {
  o << "    T tape[" << std::max(1, d.n_vars()) << "] = {};\n";
  for (int i = 0; i < d.n_states; ++i) o << "    tape[" << i << "] = x[" << i << "];\n";
  BodyPrinter(d).print_order0(o, "    ");
  for (std::size_t i = 0; i < d.output_var.size(); ++i)
    o << "    " << target << "[" << i << "] = tape[" << d.output_var[i] << "];  // " << d.output_names[i] << "\n";
  o << "    (void)in;\n";
}

}  // namespace

std::string cpp_identifier(const std::string& name) {
  std::string id;
  for (char c : name) id += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  if (id.empty() || std::isdigit(static_cast<unsigned char>(id[0]))) id = "m_" + id;
  return id;
}

std::string cpp_row_statement(const Decomposition& d, int v) { return BodyPrinter(d).statement(v); }
std::string cpp_row_name(const Decomposition& d, int v) { return BodyPrinter(d).row_name(v); }

CppSource emit_cpp(const model::Model& m, const LoweredModel& lowered, const std::string& origin,
                   const std::string& header_name, const std::vector<int>& unrolled_orders,
                   const std::vector<int>& fixed_orders) {
  const Decomposition& d = lowered.dynamics;
  const KernelInfo info = make_kernel_info(m, d);
  CppSource out;
  out.name = cpp_identifier(m.name);

  std::ostringstream h;
  h << "// Generated by taylorc from " << origin << ". Do not edit: edit the model.\n"
    << "// model " << m.name << ": " << d.n_states << " states, " << d.aux.size()
    << " auxiliary variables. Tape layout: runtime/kernel/kernel.hpp.\n"
    << "#pragma once\n\n#include <memory>\n#include <type_traits>\n\n"
    << "#include \"runtime/kernel/kernel.hpp\"\n#include \"runtime/kernel/recurrences.hpp\"\n\n"
    << "namespace taylorc::generated::" << out.name << " {\n\n"
    << "inline constexpr int n_states = " << d.n_states << ";\n"
    << "inline constexpr int n_vars = " << d.n_vars() << ";\n"
    << "inline constexpr int n_outputs = " << d.output_var.size() << ";\n"
    << "inline constexpr int n_events = " << d.event_var.size() << ";\n"
    << "inline constexpr int n_params = " << info.n_params << ";\n\n"
    << "struct Model {\n"
    << "  // All coefficients up to `order`; double calls at the orders the model\n"
    << "  // was generated for run straight-line code for that order.\n"
    << "  template <class T>\n"
    << "  static void jet(T* tape, int order, const StepInputs<T>& in) {\n";
  std::vector<int> loop_orders;  // fixed orders without a straight-line variant, each once
  for (int k : fixed_orders)
    if (std::find(unrolled_orders.begin(), unrolled_orders.end(), k) == unrolled_orders.end() &&
        std::find(loop_orders.begin(), loop_orders.end(), k) == loop_orders.end())
      loop_orders.push_back(k);
  if (!unrolled_orders.empty() || !loop_orders.empty()) {
    h << "    if constexpr (std::is_same_v<T, double>) {\n      switch (order) {\n";
    for (int k : unrolled_orders) h << "        case " << k << ": jet_fixed_" << k << "(tape, in); return;\n";
    for (int k : loop_orders)
      h << "        case " << k << ": jet_loop<T>(tape, std::integral_constant<int, " << k << ">{}, in); return;\n";
    h << "        default: break;\n      }\n    }\n";
  }
  h << "    jet_loop<T>(tape, order, in);\n"
    << "  }\n\n";
  for (int k : unrolled_orders)
    h << "  static void jet_fixed_" << k << "(double* __restrict tape, const StepInputs<double>& in);\n";
  if (!unrolled_orders.empty()) h << "\n";
  if (loop_orders.empty()) {  // (the text of the kernels without compile-time orders is unchanged)
    h << "  // Any order. flatten: the recurrences and the per-order lambda are\n"
      << "  // inlined here.\n"
      << "  template <class T>\n"
      << "  [[gnu::flatten]] static void jet_loop(T* __restrict tape, int order, const StepInputs<T>& in) {\n";
  } else {
    h << "  // Any order (Order: int, or std::integral_constant for an order known at\n"
      << "  // compile time). flatten: the recurrences and the per-order lambda are\n"
      << "  // inlined here.\n"
      << "  template <class T, class Order = int>\n"
      << "  [[gnu::flatten]] static void jet_loop(T* __restrict tape, Order order_arg, const StepInputs<T>& in) {\n"
      << "    const int order = order_arg;\n";
  }
  BodyPrinter(d).print_jet(h);
  h << "  }\n\n"
    << "  // Initial state from the parameters (order 0 of the initial-value program).\n"
    << "  template <class T>\n"
    << "  static void initial_state(const T* params, T* x) {\n"
    << "    StepInputs<T> in;\n"
    << "    in.params = params;\n";
  if (!m.modes.empty())
    h << "    const T modes[] = " << list(info.default_modes, double_text) << ";\n    in.modes = modes;\n";
  print_order0_program(h, lowered.initial, "x");
  h << "  }\n\n"
    << "  // The events' assignments at state x (order 0 of the actions program).\n"
    << "  template <class T>\n"
    << "  static void action_values([[maybe_unused]] const T* x, [[maybe_unused]] const StepInputs<T>& in,\n"
    << "                            [[maybe_unused]] T* out) {\n";
  if (!lowered.actions.output_var.empty()) print_order0_program(h, lowered.actions, "out");
  h << "  }\n\n"
    << "  static const KernelInfo& info();\n"
    << "};\n\n"
    << "template <class T>\nstd::unique_ptr<Kernel<T>> make_kernel();\n\n"
    << "}  // namespace taylorc::generated::" << out.name << "\n";
  out.header = h.str();

  std::ostringstream c;
  c << "// Generated by taylorc from " << origin << ". Do not edit: edit the model.\n"
    << "#include \"" << header_name << "\"\n\n"
    << "#include \"runtime/kernel/static_kernel.hpp\"\n\n"
    << "namespace taylorc::generated::" << out.name << " {\n\n";
  c << "const KernelInfo& Model::info() {\n"
    << "  static const KernelInfo info = [] {\n"
    << "    KernelInfo i;\n"
    << "    i.model_name = " << quoted(info.model_name) << ";\n"
    << "    i.n_states = n_states;\n    i.n_vars = n_vars;\n    i.n_step_vars = " << info.n_step_vars << ";\n"
    << "    i.state_names = " << list(info.state_names, string_text) << ";\n"
    << "    i.der_var = " << list(info.der_var, int_text) << ";\n"
    << "    i.output_names = " << list(info.output_names, string_text) << ";\n"
    << "    i.output_var = " << list(info.output_var, int_text) << ";\n";
  for (const auto& p : info.params)
    c << "    i.params.push_back({" << quoted(p.name) << ", " << p.offset << ", " << p.size << ", "
      << (p.is_array ? "true" : "false") << "});\n";
  c << "    i.n_params = n_params;\n"
    << "    i.default_params = " << list(info.default_params, double_text) << ";\n"
    << "    i.mode_names = " << list(info.mode_names, string_text) << ";\n"
    << "    i.default_modes = " << list(info.default_modes, double_text) << ";\n"
    << "    i.table_names = " << list(info.table_names, string_text) << ";\n"
    << "    i.n_piecewise = " << info.n_piecewise << ";\n";
  for (const auto& p : info.piecewise)
    c << "    i.piecewise.push_back({" << p.arg_var << ", " << list(p.breakpoints, double_text) << "});\n";
  for (const auto& t : info.tables) c << "    i.tables.push_back({" << quoted(t.name) << ", " << t.arg_var << "});\n";
  for (const auto& e : info.events) {
    c << "    {\n      EventInfo e;\n      e.name = " << quoted(e.name) << ";\n      e.var = " << e.var << ";\n"
      << "      e.direction = events::Direction::" << direction_name(e.direction) << ";\n"
      << "      e.has_finder = " << (e.has_finder ? "true" : "false") << ";\n"
      << "      e.finder = events::FinderKind::" << events::to_string(e.finder) << ";\n"
      << "      e.scale_vars = " << list(e.scale_vars, int_text) << ";\n";
    for (const auto& a : e.actions)
      c << "      e.actions.push_back({ActionInfo::Kind::" << action_name(a.kind) << ", " << a.target << ", " << a.value
        << "});\n";
    c << "      i.events.push_back(std::move(e));\n    }\n";
  }
  c << "    i.n_action_values = " << info.n_action_values << ";\n";
  if (const SensitivityInfo& s = info.sensitivity; s.active()) {
    c << "    i.sensitivity.n_base = " << s.n_base << ";\n"
      << "    i.sensitivity.wrt = " << list(s.wrt, string_text) << ";\n"
      << "    i.sensitivity.first_output = " << s.first_output << ";\n"
      << "    i.sensitivity.resets.resize(" << s.resets.size() << ");\n";
    for (std::size_t e = 0; e < s.resets.size(); ++e)
      for (const auto& r : s.resets[e])
        c << "    i.sensitivity.resets[" << e << "].push_back({" << r.state << ", " << r.hdot_output << "});\n";
  }
  c << "    return i;\n  }();\n  return info;\n}\n\n"
    << "template <class T>\nstd::unique_ptr<Kernel<T>> make_kernel() {\n"
    << "  return std::make_unique<StaticKernel<Model, T>>();\n}\n\n"
    << "template std::unique_ptr<Kernel<double>> make_kernel<double>();\n"
    << "template std::unique_ptr<Kernel<long double>> make_kernel<long double>();\n"
    << "#ifdef TAYLORC_HAS_FLOAT128\n"
    << "template std::unique_ptr<Kernel<__float128>> make_kernel<__float128>();\n"
    << "#endif\n\n"
    << "}  // namespace taylorc::generated::" << out.name << "\n";
  out.source = c.str();
  if (!unrolled_orders.empty()) {
    std::ostringstream j;
    j << "// Generated by taylorc from " << origin << ". Do not edit: edit the model.\n"
      << "#include \"" << header_name << "\"\n\n"
      << "// The sums printed as loops stay loops (unrolled by 4 at most): their code\n"
      << "// grows with the order, not its square (the same additions in the same order).\n"
      << "#if defined(__clang__)\n#define TAYLORC_NO_UNROLL _Pragma(\"nounroll\")\n"
      << "#elif defined(__GNUC__)\n#define TAYLORC_NO_UNROLL _Pragma(\"GCC unroll 4\")\n"
      << "#else\n#define TAYLORC_NO_UNROLL\n#endif\n\n"
      << "namespace taylorc::generated::" << out.name << " {\n\n";
    // T(j) of the loops' weighted sums (a load, not an int conversion).
    j << "[[maybe_unused]] constexpr double kOrders[] = {";
    const int top = *std::max_element(unrolled_orders.begin(), unrolled_orders.end());
    for (int i = 0; i <= top; ++i) j << (i ? ", " : "") << i << ".0";
    j << "};\n\n";
    for (int k : unrolled_orders) BodyPrinter(d).print_fixed_jet(j, k);
    j << "}  // namespace taylorc::generated::" << out.name << "\n";
    out.jets = j.str();
  }
  return out;
}

}  // namespace taylorc

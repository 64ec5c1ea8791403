#include "compiler/backend/cpp/straight_line.hpp"

#include <algorithm>
#include <cstddef>
#include <functional>
#include <map>
#include <set>
#include <stdexcept>
#include <vector>

namespace taylorc {

namespace {

// Whether print_row expands the operation itself (else: the generic
// statement, the loop form's rec:: call, reading and writing the tape). It
// expands every operation today; a new row kind that print_row does not
// print returns false here until it does.
bool expanded(AuxOp) { return true; }

// Whether `op` reads its operand `i` only at the order it computes (then a
// local of the same order serves it; otherwise it reads earlier orders).
bool same_order_operand(AuxOp op, std::size_t i) {
  switch (op) {
    case AuxOp::Add:
    case AuxOp::AddScalar:
    case AuxOp::Sub:
    case AuxOp::SubScalar:
    case AuxOp::ScalarSub:
    case AuxOp::Neg:
    case AuxOp::MulScalar:
    case AuxOp::DivScalar:
    case AuxOp::AngleWrap:
    case AuxOp::LinComb:
    case AuxOp::Select: return true;
    case AuxOp::Scale:
    case AuxOp::Div:
    case AuxOp::Asin:
    case AuxOp::Acos:
    case AuxOp::Atan: return i == 0;  // (a_k; the other operand at every order / order 0)
    case AuxOp::Sqrt: return true;    // (a_k; the earlier orders are its own)
    default: return false;
  }
}

// Whether a row's recurrence reads its own earlier coefficients (or its
// pair's).
bool reads_itself(AuxOp op) {
  switch (op) {
    case AuxOp::Div:
    case AuxOp::ScalarDiv:
    case AuxOp::Pow:
    case AuxOp::Sqrt:
    case AuxOp::Exp:
    case AuxOp::Log:
    case AuxOp::Sin:
    case AuxOp::Cos:
    case AuxOp::Sinh:
    case AuxOp::Cosh:
    case AuxOp::Asin:
    case AuxOp::Acos:
    case AuxOp::Atan:
    case AuxOp::Atan2: return true;
    default: return false;
  }
}

// The rows whose coefficients must be stored to the tape: those the runtime
// reads (states, derivatives, outputs, event functions and their terms,
// switching functions) and
// those a later statement reads back from it (an earlier order in the split
// form, a local of a closed guard block, the output rows' functions). The
// other rows live in locals only; their tape cells are left unspecified.
std::vector<bool> stored_rows(const Decomposition& d, bool split) {
  const int n = d.n_vars();
  std::vector<bool> stored(static_cast<std::size_t>(n), false);
  auto mark = [&](int v) {
    if (v >= 0 && v < n) stored[static_cast<std::size_t>(v)] = true;
  };
  for (int v = 0; v < d.n_states; ++v) mark(v);
  for (const auto* rows : {&d.der_var, &d.output_var, &d.event_var, &d.piecewise_arg_var, &d.table_arg_var})
    for (int v : *rows) mark(v);
  for (int v : d.event_var)
    for (int u : event_scale_vars(d, v)) mark(u);
  // Guard blocks as print_rows opens them: a new block at every change of guard.
  std::vector<int> block(static_cast<std::size_t>(n), -1);
  int current = -1, last_guard = -1, last_branch = -1;
  for (int v = d.n_states; v < n; ++v) {
    const AuxVar& a = d.var(v);
    if (a.op == AuxOp::Cos || a.op == AuxOp::Cosh) continue;  // printed with its partner
    if (v == d.n_step_vars || a.guard != last_guard || a.guard_branch != last_branch) {
      ++current;
      last_guard = a.guard;
      last_branch = a.guard_branch;
    }
    block[static_cast<std::size_t>(v)] = a.guard >= 0 ? current : -1;
    if (a.partner >= 0) block[static_cast<std::size_t>(a.partner)] = block[static_cast<std::size_t>(v)];
  }
  // (In one function the unguarded rows' locals of every order stay in
  // scope; a guarded row's go with its block, at every order.)
  auto guarded = [&](int u) { return block[static_cast<std::size_t>(u)] >= 0; };
  for (int v = d.n_states; v < n; ++v) {
    const AuxVar& a = d.var(v);
    if (!expanded(a.op)) {  // the generic statement: tape in, tape out
      mark(v);
      for (int u : a.args) mark(u);
      continue;
    }
    if (reads_itself(a.op) && (split || guarded(v))) mark(v);
    for (std::size_t i = 0; i < a.args.size(); ++i) {
      const int u = a.args[i];
      const bool earlier_orders = !same_order_operand(a.op, i) && (split || guarded(u));
      const bool other_function = split && u < d.n_step_vars && v >= d.n_step_vars;
      const bool closed_block = guarded(u) && block[static_cast<std::size_t>(u)] != block[static_cast<std::size_t>(v)];
      if (earlier_orders || other_function || closed_block) mark(u);
    }
  }
  return stored;
}

class StraightLinePrinter {
 public:
  StraightLinePrinter(std::ostream& o, const Decomposition& d, int order, const GenericRowText& g,
                      const std::string& indent, bool split, int loop_terms = 0)
      : o_(o),
        d_(d),
        order_(order),
        g_(g),
        indent_(indent),
        local_(static_cast<std::size_t>(d.n_vars()) * static_cast<std::size_t>(order + 1), false),
        stored_(stored_rows(d, split)),
        loop_terms_(loop_terms) {}

  // One function per order (and per order of the output-only rows), each
  // reading the earlier orders back from the tape, then `prefix` calling
  // them: GCC's time grows faster than linearly with a function's size
  // (register allocation, PRE, load CSE after reload), so a big model's
  // jet compiles in a fraction of the one function's time.
  void print_functions(const std::string& prefix) {
    const std::string signature = "(double* __restrict tape, const StepInputs<double>& in)";
    std::vector<std::string> calls;
    auto function = [&](const std::string& name, int k, bool outputs) {
      k_ = k;
      line("[[gnu::noinline]] static void " + name + signature + " {");
      indent_ += "  ";
      line("using T = double;");
      scalars_.clear();
      print_inputs();
      if (outputs) {
        print_rows(d_.n_step_vars, d_.n_vars());
      } else {
        for (int i = 0; i < d_.n_states; ++i) {
          if (k == 0) declare(i, "tape[" + std::to_string(index(i, 0)) + "]", false);
          else define(i, cell(d_.der_var[static_cast<std::size_t>(i)], k - 1) + " / " + fp(k));
        }
        print_rows(d_.n_states, d_.n_step_vars);
      }
      line("(void)in;");
      indent_.resize(indent_.size() - 2);
      line("}");
      std::fill(local_.begin(), local_.end(), false);  // the next function reads the tape
    };
    for (int k = 0; k <= order_; ++k) function(prefix + "_order" + std::to_string(k), k, false);
    const bool outputs = d_.n_step_vars < d_.n_vars();
    if (outputs)
      for (int k = 0; k <= order_; ++k) function(prefix + "_outputs" + std::to_string(k), k, true);
    line("static void " + prefix + signature + " {");
    for (int k = 0; k <= order_; ++k) line("  " + prefix + "_order" + std::to_string(k) + "(tape, in);");
    if (outputs) {
      line("  if (in.skip_outputs) return;");
      for (int k = 0; k <= order_; ++k) line("  " + prefix + "_outputs" + std::to_string(k) + "(tape, in);");
    }
    line("}");
  }

  void print() {
    print_inputs();
    for (int k = 0; k <= order_; ++k) {
      k_ = k;
      line("// order " + std::to_string(k));
      for (int i = 0; i < d_.n_states; ++i) {
        if (k == 0) declare(i, "tape[" + std::to_string(index(i, 0)) + "]", false);
        // Eq. 21: (x)_k = (f)_{k-1} / k
        else define(i, cell(d_.der_var[static_cast<std::size_t>(i)], k - 1) + " / " + fp(k));
      }
      print_rows(d_.n_states, d_.n_step_vars);
    }
    if (d_.n_step_vars < d_.n_vars()) {
      line("if (!skip_outputs) {  // rows only the outputs need");
      indent_ += "  ";
      for (int k = 0; k <= order_; ++k) {
        k_ = k;
        print_rows(d_.n_step_vars, d_.n_vars());
      }
      indent_.resize(indent_.size() - 2);
      line("}");
    }
  }

 private:
  // The step's inputs in locals, read before the first store to the tape.
  void print_inputs() {
    std::set<int> branches;
    bool time = false, generic = false;
    for (int v = d_.n_states; v < d_.n_vars(); ++v) {
      const AuxVar& a = d_.var(v);
      if (a.guard >= 0) branches.insert(a.guard);
      if (a.op == AuxOp::Select) branches.insert(a.index);
      if (a.op == AuxOp::Time) time = true;
      if (!expanded(a.op)) generic = true;
      // (Rows without a scalar operand have the default, a Const.)
      auto input = [&](const Scalar& sc) {
        if (sc.kind == Scalar::Kind::Const) return;
        const std::string text = g_.scalar(sc);
        if (scalars_.emplace(text, "in" + std::to_string(scalars_.size())).second)
          line("const T " + scalars_[text] + " = " + text + ";");
      };
      input(a.scalar);
      for (const LinTerm& t : a.terms) input(t.scalar);
    }
    if (time) line("const T in_t = in.t;");
    for (int p : branches) line("const std::int32_t " + branch(p) + " = in.branches[" + std::to_string(p) + "];");
    if (d_.n_step_vars < d_.n_vars()) line("const bool skip_outputs = in.skip_outputs != 0;");
    if (!generic) return;
    // Rows printed in the loop form's words need its row pointers.
    line("constexpr int s = " + std::to_string(order_ + 1) + ";");
    for (int v = 0; v < d_.n_vars(); ++v)
      line("[[maybe_unused]] T* const " + g_.row_name(v) + " = tape + " + std::to_string(v) + " * s;");
  }

  void print_rows(int first, int last) {
    for (int v = first; v < last; ++v) {
      const AuxVar& a = d_.var(v);
      if (a.op == AuxOp::Cos || a.op == AuxOp::Cosh) continue;  // with its partner
      set_guard(a.guard, a.guard_branch);
      if (k_ == 0) line("// " + name(v) + " = " + a.text);
      print_row(v);
    }
    set_guard(-1, -1);
  }

  // Rows only one piecewise branch needs run only while it is active; the
  // locals of the block go out of scope after it (later reads: the tape).
  void set_guard(int guard, int branch_index) {
    if (guard == guard_ && branch_index == guard_branch_) return;
    if (guard_ >= 0) {
      indent_.resize(indent_.size() - 2);
      line("}");
      for (std::size_t c : scoped_) local_[c] = false;
      scoped_.clear();
    }
    guard_ = guard;
    guard_branch_ = branch_index;
    if (guard < 0) return;
    line("if (" + branch(guard) + " == " + std::to_string(branch_index) + ") {");
    indent_ += "  ";
  }

  void print_row(int v) {
    const AuxVar& a = d_.var(v);
    const int k = k_;
    auto arg = [&](std::size_t i, int j) { return cell(a.args[i], j); };
    auto ak = [&](std::size_t i) { return arg(i, k); };
    const std::string s = scalar(a.scalar);  // used by the *Scalar rows only
    switch (a.op) {
      case AuxOp::Time: return define(v, k == 0 ? "in_t" : k == 1 ? "T(1)" : "T(0)");
      case AuxOp::FromScalar: return define(v, k == 0 ? s : "T(0)");
      case AuxOp::Add: return define(v, ak(0) + " + " + ak(1));
      case AuxOp::AddScalar: return define(v, k == 0 ? ak(0) + " + " + s : ak(0));
      case AuxOp::Sub: return define(v, ak(0) + " - " + ak(1));
      case AuxOp::SubScalar: return define(v, k == 0 ? ak(0) + " - " + s : ak(0));
      case AuxOp::ScalarSub: return define(v, k == 0 ? s + " - " + ak(0) : "-" + ak(0));
      case AuxOp::Neg: return define(v, "-" + ak(0));
      case AuxOp::LinComb: return define(v, lin_comb(a, k));
      case AuxOp::Mul: return define(v, convolution(a.args[0], a.args[1], 0));
      case AuxOp::Scale: return define(v, ak(0) + " * " + arg(1, 0));  // b constant over the step
      case AuxOp::MulScalar: return define(v, ak(0) + " * " + s);
      case AuxOp::Div: return define(v, "(" + ak(0) + " - " + convolution(a.args[1], v, 1) + ") / " + arg(1, 0));
      case AuxOp::DivScalar: return define(v, ak(0) + " / " + s);
      case AuxOp::ScalarDiv:
        return define(v, k == 0 ? s + " / " + ak(0) : "-" + convolution(a.args[0], v, 1) + " / " + arg(0, 0));
      case AuxOp::Square: return define(v, symmetric_sum(v, a.args[0], 0));
      case AuxOp::Pow: {
        if (k == 0) return define(v, "math::pow(" + ak(0) + ", " + g_.literal(a.exponent) + ")");
        const std::string p1 = "(" + g_.literal(a.exponent) + " + T(1))";
        std::string sum = "T(0)";
        for (int j = 1; j <= k; ++j)
          sum = mul_add("(" + fp(j) + " * " + p1 + " / " + fp(k) + " - T(1)) * " + arg(0, j), cell(v, k - j), sum);
        return define(v, sum + " / " + arg(0, 0));
      }
      case AuxOp::Sqrt:
        if (k == 0) return define(v, "math::sqrt(" + ak(0) + ")");
        return define(v, "(" + ak(0) + " - " + symmetric_sum(v, v, 1) + ") / (T(2) * " + cell(v, 0) + ")");
      case AuxOp::Exp:
        if (k == 0) return define(v, "math::exp(" + ak(0) + ")");
        return define(v, weighted(a.args[0], v, k) + " / " + fp(k));
      case AuxOp::Log:
        if (k == 0) return define(v, "math::log(" + ak(0) + ")");
        return define(v, "(" + ak(0) + " - " + weighted(v, a.args[0], k - 1) + " / " + fp(k) + ") / " + arg(0, 0));
      case AuxOp::Sin:
      case AuxOp::Sinh: {
        const bool trig = a.op == AuxOp::Sin;
        if (k == 0) {
          define(v, std::string(trig ? "math::sin(" : "math::sinh(") + ak(0) + ")");
          return define(a.partner, std::string(trig ? "math::cos(" : "math::cosh(") + ak(0) + ")");
        }
        define(v, weighted(a.args[0], a.partner, k) + " / " + fp(k));
        return define(a.partner, (trig ? "-" : "") + weighted(a.args[0], v, k) + " / " + fp(k));
      }
      case AuxOp::Asin:
      case AuxOp::Acos:
      case AuxOp::Atan: {
        const char* fn = a.op == AuxOp::Asin ? "asin" : a.op == AuxOp::Acos ? "acos" : "atan";
        if (k == 0) return define(v, std::string("math::") + fn + "(" + ak(0) + ")");
        const std::string sign = a.op == AuxOp::Acos ? "T(-1)" : "T(1)";
        return define(
            v, "(" + sign + " * " + ak(0) + " - " + weighted(v, a.args[1], k - 1) + " / " + fp(k) + ") / " + arg(1, 0));
      }
      case AuxOp::Atan2: {
        if (k == 0) return define(v, "math::atan2(" + ak(0) + ", " + ak(1) + ")");
        const std::string num =
            "(" + weighted(a.args[0], a.args[1], k) + " - " + weighted(a.args[1], a.args[0], k) + ")";
        return define(v, "(" + num + " - " + weighted(v, a.args[2], k - 1) + ") / (" + fp(k) + " * " + arg(2, 0) + ")");
      }
      case AuxOp::AngleWrap:  // a's series from order 1 on
        return define(v, k == 0 ? "math::atan2(math::sin(" + ak(0) + "), math::cos(" + ak(0) + "))" : ak(0));
      case AuxOp::Select: {
        // As the loop form's switch: branch i picks args[i], anything else the last.
        std::string e = ak(a.args.size() - 1);
        for (std::size_t i = a.args.size() - 1; i-- > 0;)
          e = "(" + branch(a.index) + " == " + std::to_string(i) + " ? " + ak(i) + " : " + e + ")";
        return define(v, e);
      }
      default: break;
    }
    // Not expanded here: the loop form's statement at this order; readers
    // then load its coefficients from the tape.
    line("{ const int k = " + std::to_string(k) + "; " + g_.statement(v) + " }");
  }

  std::string lin_comb(const AuxVar& a, int k) {
    return cpp_lin_comb(
        a, k == 0, [&](int v) { return cell(v, k); }, [&](const Scalar& sc) { return scalar(sc); });
  }

  // sum_{j=lo..k} a_j b_{k-j}
  std::string convolution(int a, int b, int lo) {
    return sum(
        lo, k_, a, b,
        [&](int j) {
          return Term{cell(a, j), cell(b, k_ - j)};
        },
        "");
  }
  // sum_{j=1..hi} T(j) a_j b_{k-j}
  std::string weighted(int a, int b, int hi) {
    return sum(
        1, hi, a, b,
        [&](int j) {
          return Term{fp(j) + " * " + cell(a, j), cell(b, k_ - j)};
        },
        "kOrders[j] * ");
  }
  // s = sum_{j=lo..(k+1)/2-1} a_j a_{k-j}; s += s; k even:
  // s = mul_add(a_{k/2}, a_{k/2}, s) (a temporary, so that s is computed once).
  std::string symmetric_sum(int v, int a, int lo) {
    const std::string s = sum(
        lo, (k_ + 1) / 2 - 1, a, a,
        [&](int j) {
          return Term{cell(a, j), cell(a, k_ - j)};
        },
        "");
    const std::string tmp = "s" + std::to_string(v) + "_" + std::to_string(k_);
    line("const T " + tmp + " = " + s + ";");
    std::string r = "(" + tmp + " + " + tmp + ")";
    if (k_ % 2 == 0) r = mul_add(cell(a, k_ / 2), cell(a, k_ / 2), r);
    return r;
  }

  // The factors x, y of one term of a sum of products.
  struct Term {
    std::string x, y;
  };
  // math::mul_add(x, y, s): s + x y, fused for double (recurrences.hpp).
  static std::string mul_add(const std::string& x, const std::string& y, const std::string& s) {
    return "math::mul_add(" + x + ", " + y + ", " + s + ")";
  }

  // s = T(0); s = mul_add(term(j).x, term(j).y, s) for j = lo..hi, as
  // rec::convolution accumulates. Expanded, or (with
  // loop_terms_ > 0, from that many terms on) the run of terms whose cells
  // a_j, b_{k-j} are on the tape as a loop with constant bounds that the
  // compiler must not unroll (`factor` a_j, b_{k-j} its body), the terms at
  // either end that read this order's locals expanded around it, into a
  // temporary: the same operations in the same order, so the same bits.
  std::string sum(int lo, int hi, int a, int b, const std::function<Term(int)>& term, const std::string& factor) {
    auto on_tape = [&](int j) { return !local_[index(a, j)] && !local_[index(b, k_ - j)]; };
    int first = lo, last = hi;  // the loop's run: [first, last]
    while (first <= hi && !on_tape(first)) ++first;
    last = first;
    while (last + 1 <= hi && on_tape(last + 1)) ++last;
    auto accumulate = [&](int j, const std::string& s) {
      const Term t = term(j);
      return mul_add(t.x, t.y, s);
    };
    if (loop_terms_ <= 0 || first > hi || last - first + 1 < loop_terms_) {
      std::string s = "T(0)";
      for (int j = lo; j <= hi; ++j) s = accumulate(j, s);
      return s;
    }
    for (int j = first; j <= last; ++j) (void)term(j);  // (cell() checks that they are stored)
    const std::string tmp = "t" + std::to_string(temps_++);
    std::string head = "T(0)";
    for (int j = lo; j < first; ++j) head = accumulate(j, head);
    line("T " + tmp + " = " + head + ";");
    line("TAYLORC_NO_UNROLL for (int j = " + std::to_string(first) + "; j <= " + std::to_string(last) + "; ++j) " +
         tmp + " = " +
         mul_add(factor + "tape[" + std::to_string(index(a, 0)) + " + j]",
                 "tape[" + std::to_string(index(b, k_)) + " - j]", tmp) +
         ";");
    for (int j = last + 1; j <= hi; ++j) line(tmp + " = " + accumulate(j, tmp) + ";");
    return tmp;
  }

  // (v)_k = expr, a local and its tape cell.
  void define(int v, const std::string& expr) { declare(v, expr, stored_[static_cast<std::size_t>(v)]); }
  void declare(int v, const std::string& expr, bool store) {
    const std::size_t c = index(v, k_);
    line("const T " + local_name(v, k_) + " = " + expr + ";" +
         (store ? " tape[" + std::to_string(c) + "] = " + local_name(v, k_) + ";" : ""));
    local_[c] = true;
    if (guard_ >= 0) scoped_.push_back(c);
  }

  std::string cell(int v, int j) const {
    const std::size_t c = index(v, j);
    if (local_[c]) return local_name(v, j);
    if (!stored_[static_cast<std::size_t>(v)])  // a gap in stored_rows, not a model error
      throw std::logic_error("straight-line C++: row " + std::to_string(v) + " is read from the tape but not stored");
    return "tape[" + std::to_string(c) + "]";
  }
  std::size_t index(int v, int j) const {
    return static_cast<std::size_t>(v) * static_cast<std::size_t>(order_ + 1) + static_cast<std::size_t>(j);
  }
  static std::string local_name(int v, int j) { return "c" + std::to_string(v) + "_" + std::to_string(j); }
  std::string name(int v) const {
    return v < d_.n_states ? d_.state_names[static_cast<std::size_t>(v)] : "u" + std::to_string(v);
  }
  static std::string fp(int j) { return "T(" + std::to_string(j) + ")"; }
  static std::string branch(int p) { return "branch" + std::to_string(p); }
  std::string scalar(const Scalar& s) const {
    if (s.kind == Scalar::Kind::Const) return g_.scalar(s);
    return scalars_.at(g_.scalar(s));
  }
  void line(const std::string& text) { o_ << indent_ << text << "\n"; }

  std::ostream& o_;
  const Decomposition& d_;
  int order_;
  const GenericRowText& g_;
  std::string indent_;
  int k_ = 0;
  std::vector<bool> local_;   // per tape cell: a local of that name is in scope
  std::vector<bool> stored_;  // per row: stored to the tape (stored_rows)
  int loop_terms_ = 0;        // sums of this many tape terms or more as loops (0: never)
  int temps_ = 0;             // the sums' temporaries printed so far
  int guard_ = -1, guard_branch_ = -1;
  std::vector<std::size_t> scoped_;             // cells declared inside the open guard block
  std::map<std::string, std::string> scalars_;  // the loop form's text -> the local holding it
};

}  // namespace

std::string cpp_lin_comb(const AuxVar& a, bool order_zero, const std::function<std::string(int v)>& coefficient,
                         const std::function<std::string(const Scalar&)>& scalar) {
  std::string e;
  for (const LinTerm& t : a.terms) {
    if (t.var < 0 && !order_zero) continue;
    std::string x = t.var < 0 ? scalar(t.scalar) : coefficient(t.var);
    if (t.scaled) x = "(" + x + " * " + scalar(t.scalar) + ")";
    e += e.empty() ? (t.negate ? "-" : "") + x : (t.negate ? " - " : " + ") + x;
  }
  return e;
}

void print_straight_line_jet(std::ostream& o, const Decomposition& d, int order, const GenericRowText& generic,
                             const std::string& indent) {
  StraightLinePrinter(o, d, order, generic, indent, false).print();
}

void print_straight_line_functions(std::ostream& o, const Decomposition& d, int order, const GenericRowText& generic,
                                   const std::string& prefix, int loop_terms) {
  StraightLinePrinter(o, d, order, generic, "", true, loop_terms).print_functions(prefix);
}

}  // namespace taylorc

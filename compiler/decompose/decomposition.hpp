// The Taylor decomposition: the model's right-hand side, outputs and event
// functions as a sequence of elementary auxiliary variables
//
//     u_v = op(operands)        v = n_states, n_states + 1, ...
//
// each with a recurrence for its k-th normalised Taylor coefficient
// (taylor-method.md §1, implemented once in runtime/kernel/recurrences.hpp).
// Every backend executes exactly this sequence, so they agree coefficient by
// coefficient.
//
// Variables 0 .. n_states-1 are the states. Auxiliary variables are in
// evaluation order: at order k each reads its operands' coefficients up to k
// (operands always precede it), except the sin/cos and sinh/cosh pairs, which
// are computed together by the first row of the pair.
#pragma once

#include <string>
#include <vector>

#include "compiler/model/model.hpp"

namespace taylorc {

// An order-0-only input: the same value for every coefficient of order 0 and
// zero for every higher order. Constant over a step.
struct Scalar {
  enum class Kind {
    Const,         // value
    Param,         // StepInputs::params[index]
    Mode,          // StepInputs::modes[index]
    TableSegment,  // StepInputs::table_segments[index] (table * 5 + {x_i, c0..c3})
  };
  Kind kind = Kind::Const;
  double value = 0.0;
  int index = -1;
  // Const only: the scalar is 1 / value, rounded in the kernel's type, so a
  // division by 3 made a multiplication stays exact to long double and
  // __float128 precision (a double 1/3 would not).
  bool reciprocal = false;
  bool operator==(const Scalar&) const = default;
};

// Elementary operations. Operand conventions: `a`, `b`, `c` are variable
// indices (rows of the tape), `s` is a Scalar.
enum class AuxOp {
  Time,        // u = t: (u)_0 = t, (u)_1 = 1
  FromScalar,  // u = s
  Add,         // a + b
  AddScalar,   // a + s
  Sub,         // a - b
  SubScalar,   // a - s
  ScalarSub,   // s - a
  Neg,         // -a
  Mul,         // a * b
  Scale,       // a * b, b constant over the step (coefficients of order >= 1 zero): (u)_k = a_k b_0
  MulScalar,   // a * s    (division by a constant becomes this with 1/c)
  Div,         // a / b
  DivScalar,   // a / s    (s a runtime scalar; constants use MulScalar)
  ScalarDiv,   // s / a
  Square,      // a^2, with half the products
  Pow,         // a^exponent, exponent a non-integer constant
  Sqrt,        // sqrt(a)
  Exp,         // exp(a)
  Log,         // log(a)
  Sin,         // sin(a); first row of the pair, computes the Cos row `partner` too
  Cos,         // cos(a); filled by its Sin partner
  Sinh,        // sinh(a); first row of the pair, computes the Cosh row `partner` too
  Cosh,        // cosh(a); filled by its Sinh partner
  Asin,        // asin(a), b = sqrt(1 - a^2)              (Eq. 12 with cos = b)
  Acos,        // acos(a), b = sqrt(1 - a^2)
  Atan,        // atan(a), b = 1 + a^2
  Atan2,       // atan2(a, b), c = a^2 + b^2
  AngleWrap,   // atan2(sin(a), cos(a)): a wrapped into (-pi, pi]; its series is a's from order 1 on
  Select,      // piecewise: the row args[StepInputs::branches[index]]
  LinComb,     // sum of `terms` in order (n-ary linear combination, see LinTerm)
};

// One term of a LinComb row. Its value at order k: a scalar term (var < 0)
// is `scalar` at order 0 and nothing at higher orders; a row term is
// (var)_k, or scalar * (var)_k when `scaled`. The row is
//
//     (u)_k = ((t_0 (+|-) t_1) (+|-) t_2) ...     (`negate`: -, and -t_0 first)
//
// left to right in term order: exactly what the chain of binary Add / Sub /
// AddScalar / SubScalar / MulScalar / Neg rows it replaces computed, so the
// coefficients are the same bit for bit (lin_comb.cpp forms these rows).
// Backends may start the sum from -0.0 (the identity of IEEE addition) and
// add scalar terms as -0.0 at orders >= 1.
struct LinTerm {
  int var = -1;
  bool negate = false;
  bool scaled = false;
  Scalar scalar;  // scalar terms, and the factor of scaled ones
  bool operator==(const LinTerm&) const = default;
};

struct AuxVar {
  AuxOp op = AuxOp::Time;
  std::vector<int> args;  // variable indices, all < this variable's index
  Scalar scalar;          // for the *Scalar ops and FromScalar
  double exponent = 0.0;  // Pow
  int partner = -1;       // Sin/Cos, Sinh/Cosh: the other row of the pair
  int index = -1;         // Select: the piecewise definition
  // LinComb: the terms; `args` holds the rows of the row terms, in order.
  std::vector<LinTerm> terms;
  // The row is needed only while piecewise definition `guard` is in branch
  // `guard_branch` (it feeds nothing but that branch); -1: always needed.
  // Backends may skip it otherwise: its coefficients are then unspecified.
  int guard = -1;
  int guard_branch = -1;
  std::string text;  // readable form of the expression it computes
};

struct Decomposition {
  std::string model_name;
  int n_states = 0;
  std::vector<std::string> state_names;
  std::vector<AuxVar> aux;  // variable n_states + i is aux[i]

  std::vector<int> der_var;  // per state: the row holding its derivative
  std::vector<int> output_var;
  std::vector<std::string> output_names;
  std::vector<int> event_var;  // event functions (G-stop), see the model's events
  std::vector<std::string> event_names;
  // G-stop switching functions: the row of each piecewise definition's
  // argument and of each table's argument (-1: the table is not used).
  std::vector<int> piecewise_arg_var;
  std::vector<int> table_arg_var;

  // Rows [0, n_step_vars) hold everything a step needs (derivatives, event
  // and switching functions); the rows after them only serve the outputs.
  int n_step_vars = 0;

  int n_vars() const { return n_states + static_cast<int>(aux.size()); }
  const AuxVar& var(int v) const { return aux[v - n_states]; }
};

// Lowers a checked model: hash-consed DAG (CSE), then decomposition. The
// right-hand side decomposition has the states as variables; `initial` is a
// decomposition with no states whose outputs are the initial values;
// `actions` has the states as variables and one output per event assignment
// (events in order, assignments in order), evaluated at order 0 at an event.
struct LoweredModel {
  Decomposition dynamics;
  Decomposition initial;
  Decomposition actions;
};

// linear_combinations: chains of linear rows in the dynamics as LinComb rows
// (lin_comb.hpp; the same coefficients bit for bit); false keeps them binary.
LoweredModel decompose(const model::Model& m, bool linear_combinations = true);

// Checks the invariants above (operands precede their users, pairs adjacent
// and consistent, indices in range); throws std::logic_error naming the row.
void verify(const Decomposition& d);

// Marks the rows that only one branch of one piecewise definition needs
// (AuxVar::guard), so that backends compute only the active branch.
void assign_branch_guards(Decomposition& d);

// The rows of the terms of an event function (EventInfo::scale_vars): the
// operands of a top-level sum or difference of two rows or of a row and a
// scalar; empty for any other operation.
std::vector<int> event_scale_vars(const Decomposition& d, int event_var);

// One line per auxiliary variable, e.g. "u7 = u5 * u6    # x^2 * r".
std::string to_string(const Decomposition& d);

}  // namespace taylorc

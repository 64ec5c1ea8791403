// The C++ backend's fixed-order jet: the whole jet of one decomposition at
// one order K as straight-line code, the way the JIT's unrolled shape is
// built, so that GCC needs no loop unrolling, inlining or alias analysis to
// see it:
//
//   - every coefficient is a local constant (c<row>_<order>), stored to the
//     tape (which is __restrict: nothing else is written) only where the
//     runtime or a later statement reads it back (stored_rows: the other
//     rows' cells stay unspecified);
//   - the convolutions are printed expanded, with constant indices and
//     constant factors (T(j), the pow factors), in exactly the operation
//     order of runtime/kernel/recurrences.hpp (sums from T(0), left to
//     right), so the results are bit-identical to the interpreter's;
//   - the step's inputs (t, parameters, modes, table segments, branches) are
//     read once, before the first store.
//
// Rows of an operation this printer does not expand would run the generic
// statement (the rec:: call of the loop form) at a constant k and be read
// back from the tape; today it expands every operation.
#pragma once

#include <functional>
#include <ostream>
#include <string>

#include "compiler/decompose/decomposition.hpp"

namespace taylorc {

// How the loop form of the C++ backend prints rows: the fallback.
struct GenericRowText {
  std::function<std::string(int v)> statement;  // row v at order `k` (a variable in scope); "" for Cos/Cosh
  std::function<std::string(int v)> row_name;   // the name of row v's coefficient pointer
  std::function<std::string(const Scalar&)> scalar;
  std::function<std::string(double)> literal;  // T(...)
};

// A LinComb row's coefficient as one C++ expression: its terms left to right,
// as the interpreter adds them; `coefficient(v)` names row v's coefficient of
// the order printed, and the scalar terms count only when `order_zero`. Both
// C++ forms (loop and straight-line) print it.
std::string cpp_lin_comb(const AuxVar& a, bool order_zero, const std::function<std::string(int v)>& coefficient,
                         const std::function<std::string(const Scalar&)>& scalar);

// Prints the body of `void f(T* __restrict tape, const StepInputs<T>& in)`
// (T a type alias in scope) computing orders 0..order of every row, the
// output-only rows unless in.skip_outputs; `indent` prefixes every line.
void print_straight_line_jet(std::ostream& o, const Decomposition& d, int order, const GenericRowText& generic,
                             const std::string& indent);

// The same jet as file-local functions, one per order (each reads the
// earlier orders from the tape; for big models, whose one function takes GCC
// minutes): prints `static void <prefix>(double* __restrict tape, const
// StepInputs<double>& in)` and the functions it calls. loop_terms > 0: the
// sums of that many terms or more that read only earlier orders print as
// loops with constant bounds, unrolled by 4 at most (TAYLORC_NO_UNROLL, a macro the
// file defines): code that grows with rows x order, not rows x order^2, for
// high orders of big models; the same operations in the same order.
void print_straight_line_functions(std::ostream& o, const Decomposition& d, int order, const GenericRowText& generic,
                                   const std::string& prefix, int loop_terms = 0);

}  // namespace taylorc

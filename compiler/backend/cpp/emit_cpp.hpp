// The C++ backend: prints a decomposition as readable, specialised C++
// (sizes are compile-time constants, the code is templated on the scalar
// type). Printed from the Decomposition itself: one statement per row.
#pragma once

#include <string>
#include <vector>

#include "compiler/decompose/decomposition.hpp"

namespace taylorc {

struct CppSource {
  std::string header;  // <name>.hpp: the kernel templates
  std::string source;  // <name>.cpp: instantiations for double, long double, __float128
  // <name>_jets.cpp: the straight-line double jets (Model::jet_fixed_<K>), a
  // translation unit of its own so that the build compiles it in parallel
  // with the loop forms and with its own flags; empty without unrolled orders.
  std::string jets;
  std::string name;  // C++ identifier of the model (namespace and file stem)
};

// `origin` is named in the banner (the model file); the .cpp includes the
// header as `header_name`. For each of `unrolled_orders` the double kernel
// is printed as straight-line code (fast; its compile time grows with rows x
// order^2, so for small models). For each of `fixed_orders` (not unrolled)
// the double kernel runs the loop form instantiated with the order as a
// compile-time constant: constant row offsets and trip counts, at the
// compile cost of one more instantiation of the loop form (for big models'
// usual orders). Other orders and types run the loop form at a runtime order.
CppSource emit_cpp(const model::Model& m, const LoweredModel& lowered, const std::string& origin,
                   const std::string& header_name, const std::vector<int>& unrolled_orders = {},
                   const std::vector<int>& fixed_orders = {});

// Row v of the loop form at order `k` (a variable in scope) as the scalar
// kernel prints it (rec:: calls on the row pointers, inputs read as
// in.t/in.params[i]/...; "" for the Cos/Cosh partner rows), and the name of
// row v's coefficient pointer: the C++ batch emitter prints the same text
// on vector lanes.
std::string cpp_row_statement(const Decomposition& d, int v);
std::string cpp_row_name(const Decomposition& d, int v);

// A valid C++ identifier from a model name.
std::string cpp_identifier(const std::string& name);

}  // namespace taylorc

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
  std::string name;    // C++ identifier of the model (namespace and file stem)
};

// `origin` is named in the banner (the model file); the .cpp includes the
// header as `header_name`. For each of `unrolled_orders` the double kernel
// gets a variant with the order as a compile-time constant, which the
// compiler unrolls completely (fast for small models, long to compile for
// big ones); other orders and types run the loop over orders.
CppSource emit_cpp(const model::Model& m, const LoweredModel& lowered, const std::string& origin,
                   const std::string& header_name, const std::vector<int>& unrolled_orders = {});

// A valid C++ identifier from a model name.
std::string cpp_identifier(const std::string& name);

}  // namespace taylorc

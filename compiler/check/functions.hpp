// The built-in elementary functions callable by name.
#pragma once

#include <string_view>

#include "compiler/model/model.hpp"

namespace taylorc::check {

struct Function {
  std::string_view name;
  model::Func func;
  int arity;
  // Used by constant folding; exactly one is set, matching the arity.
  double (*unary)(double) = nullptr;
  double (*binary)(double, double) = nullptr;
};

// The function called `name`, or null.
const Function* find_function(std::string_view name);

// Evaluates an elementary operation on constants (also + - * / neg and pow,
// which are not callable by name). The result may be non-finite; the caller
// decides what that means.
double evaluate(model::Func func, double a, double b = 0.0);

}  // namespace taylorc::check

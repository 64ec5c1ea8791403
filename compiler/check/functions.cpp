#include "compiler/check/functions.hpp"

#include <array>
#include <cmath>

namespace taylorc::check {

namespace {

using model::Func;

const std::array kFunctions = {
    Function{"sqrt", Func::Sqrt, 1, [](double x) { return std::sqrt(x); }},
    Function{"exp", Func::Exp, 1, [](double x) { return std::exp(x); }},
    Function{"log", Func::Log, 1, [](double x) { return std::log(x); }},
    Function{"sin", Func::Sin, 1, [](double x) { return std::sin(x); }},
    Function{"cos", Func::Cos, 1, [](double x) { return std::cos(x); }},
    Function{"tan", Func::Tan, 1, [](double x) { return std::tan(x); }},
    Function{"asin", Func::Asin, 1, [](double x) { return std::asin(x); }},
    Function{"acos", Func::Acos, 1, [](double x) { return std::acos(x); }},
    Function{"atan", Func::Atan, 1, [](double x) { return std::atan(x); }},
    Function{"atan2", Func::Atan2, 2, nullptr, [](double y, double x) { return std::atan2(y, x); }},
    Function{"sinh", Func::Sinh, 1, [](double x) { return std::sinh(x); }},
    Function{"cosh", Func::Cosh, 1, [](double x) { return std::cosh(x); }},
    Function{"tanh", Func::Tanh, 1, [](double x) { return std::tanh(x); }},
};

}  // namespace

const Function* find_function(std::string_view name) {
  for (const auto& f : kFunctions)
    if (f.name == name) return &f;
  return nullptr;
}

double evaluate(Func func, double a, double b) {
  switch (func) {
    case Func::Add: return a + b;
    case Func::Sub: return a - b;
    case Func::Mul: return a * b;
    case Func::Div: return a / b;
    case Func::Neg: return -a;
    case Func::Pow: return std::pow(a, b);
    default: break;
  }
  for (const auto& f : kFunctions)
    if (f.func == func) return f.unary ? f.unary(a) : f.binary(a, b);
  return std::nan("");
}

}  // namespace taylorc::check

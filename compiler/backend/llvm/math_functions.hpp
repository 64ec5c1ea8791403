// Calls of the elementary functions needed at order 0. They are the C
// library's (sin, sinl, ...), resolved from the process when the object is
// linked, so the JIT and the interpreter (which calls the same libm through
// std::sin) agree bit for bit. sqrt is the LLVM intrinsic: a correctly
// rounded instruction, like std::sqrt. pow of the exponents +-1.5 is
// math::pow's root, product and division (scalar_math.hpp), inline for
// a constant exponent, else in a module function that tests the exponent.
#pragma once

#include <llvm/ADT/ArrayRef.h>
#include <llvm/IR/IRBuilder.h>

#include "compiler/backend/llvm/ir_types.hpp"

namespace taylorc::llvm_backend {

enum class MathFn { Sqrt, Exp, Log, Pow, Sin, Cos, Sinh, Cosh, Asin, Acos, Atan, Atan2 };

// Declares the function in the builder's module on first use (marked as
// touching no memory: errno is not observed by kernels) and calls it.
llvm::Value* call_math(llvm::IRBuilder<>& ir, ScalarType s, MathFn fn, llvm::ArrayRef<llvm::Value*> args);

}  // namespace taylorc::llvm_backend

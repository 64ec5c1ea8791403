// The LLVM types of the kernel ABI (runtime/kernel/kernel.hpp): the scalar
// type and StepInputs<T>, whose IR layout is checked against the C++ one.
#pragma once

#include <string>
#include <type_traits>

#include <llvm/IR/DerivedTypes.h>
#include <llvm/IR/LLVMContext.h>
#include <llvm/IR/Module.h>

namespace taylorc::llvm_backend {

enum class ScalarType { Double, LongDouble };

template <class T>
constexpr ScalarType scalar_type_of() {
  static_assert(std::is_same_v<T, double> || std::is_same_v<T, long double>,
                "the LLVM backend supports double and long double");
  return std::is_same_v<T, double> ? ScalarType::Double : ScalarType::LongDouble;
}

const char* to_string(ScalarType s);

// double, or x86_fp80 for long double (x86 only: elsewhere long double has
// another format and the backend refuses it).
llvm::Type* scalar_llvm_type(llvm::LLVMContext& ctx, ScalarType s);

// Field numbers of the StepInputs struct type.
enum StepInputsField : unsigned {
  kFieldT = 0,
  kFieldParams,
  kFieldModes,
  kFieldTableSegments,
  kFieldBranches,
  kFieldSkipOutputs,
};

// { T t; ptr params; ptr modes; ptr table_segments; ptr branches;
//   i32 skip_outputs }. Throws
// CompileError if the module's data layout places a field elsewhere than
// the C++ compiler does.
llvm::StructType* step_inputs_type(llvm::Module& m, ScalarType s);

}  // namespace taylorc::llvm_backend

// Decomposition -> llvm::Module: the kernel's entry points in the chosen
// code shape.
//
//   void taylorc_jet(T* tape, i32 order, const StepInputs<T>* in)
//       Unrolled: order fixed at compile time (ModuleSpec::order);
//       Compact: any order.
//   void taylorc_jet_order0(T*, i32, const StepInputs<T>*)
//       Unrolled only: order 0 (stride 1), which outputs, saltations and
//       branch selection ask for; other orders run the compact fallback.
//   void taylorc_initial_state(const T* params, const T* modes, T* x)
//       The initial state; modes are passed because the interpreter gives
//       initial expressions the model's default modes.
//   void taylorc_action_values(const T* x, const StepInputs<T>* in, T* out)
//       The values assigned by events at state x (Kernel::action_values).
#pragma once

#include <memory>
#include <string>

#include <llvm/IR/LLVMContext.h>
#include <llvm/IR/Module.h>

#include "compiler/backend/llvm/emit_common.hpp"
#include "compiler/backend/llvm/jit_options.hpp"

namespace taylorc::llvm_backend {

inline constexpr const char* kJetSymbol = "taylorc_jet";
inline constexpr const char* kJetOrderZeroSymbol = "taylorc_jet_order0";
inline constexpr const char* kInitialStateSymbol = "taylorc_initial_state";
inline constexpr const char* kActionValuesSymbol = "taylorc_action_values";

// Options resolved against one model: what is compiled.
struct ModuleSpec {
  JitShape shape = JitShape::Compact;  // never Auto
  int order = -1;                      // Unrolled: the compiled order
  bool compact_fallback = true;        // Unrolled: other orders run Compact code compiled on demand
  bool quick_codegen = false;          // Unrolled: JitOptions::quick_codegen applies
  EmitConfig config;
  InputCounts counts;
};

// Auto picks Unrolled when an order is known and the estimated cold
// compile time (unrolled_cost, in sum terms, over the rate of the code
// generation that applies) fits JitOptions::auto_compile_budget_s. Explicit
// Unrolled is refused beyond a hard limit, where compile time and memory
// would explode. O3: ~0.1 s per 1000 terms (kepler at order 19 is ~1600
// terms), measured on the 2.1 GHz EPYC of docs/benchmarks.md. Quick code
// generation: ~31000 terms a second, the slowest of the fastest cold
// compiles of HORUS at 15 and 18 and horus_wind at 13 (21,300, 29,000 and
// 25,100 terms: 0.67, 0.90, 0.81 s) on the AVX-512 EPYC ("khigh"); the
// same compiles of the code before that round ran at ~28,000.
inline constexpr double kO3TermsPerSecond = 10000.0;
inline constexpr double kQuickTermsPerSecond = 31000.0;
// From this size on JitOptions::quick_codegen applies (smaller unrolled
// code compiles in well under 0.5 s with O3 anyway).
inline constexpr double kQuickCodegenMinCost = 5000.0;
inline constexpr double kUnrolledMaxCost = 1.0e6;
inline constexpr int kMaxOrder = 10000;

// Estimated cold compile seconds of the unrolled shape of that cost.
double unrolled_compile_seconds(double cost, bool quick_codegen);

// Validates the options (CompileError on nonsense) and resolves Auto.
ModuleSpec resolve_spec(const Decomposition& dynamics, const JitOptions& opts, ScalarType scalar,
                        const InputCounts& counts);

// The module, with the given target triple and data layout (the layout of
// StepInputs is checked against it).
std::unique_ptr<llvm::Module> emit_module(llvm::LLVMContext& ctx, const LoweredModel& lowered, const ModuleSpec& spec,
                                          const std::string& triple, const llvm::DataLayout& layout);

}  // namespace taylorc::llvm_backend

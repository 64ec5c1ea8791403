// Verification and the new pass manager's O3 pipeline.
#pragma once

#include <cstddef>
#include <string>

#include <llvm/IR/Module.h>
#include <llvm/Target/TargetMachine.h>

namespace taylorc::llvm_backend {

// Throws CompileError carrying the verifier's report. Run on every module
// before optimisation: the optimiser assumes valid IR, and Debian's LLVM has
// no assertions to catch what it would do with invalid IR.
void verify_module(const llvm::Module& m);

// The default per-module O3 pipeline, with the target's cost model (so the
// vectorisers know the host's vector width). The SLP vectoriser can be left
// out: without reassociation the recurrences' sums are serial chains it
// rarely packs, and on unrolled code it cost ~40% of the optimisation time
// for no measured speed-up.
//
// quick: functions marked kQuickOptimiseAttr (and noinline) get only
// EarlyCSE and InstSimplify, the rest O3. For the unrolled shape's
// straight-line segments O3 finds almost nothing to improve (the emitter
// already writes SSA values, constant indices and folded factors) but was
// half of the compile time (HORUS: GVN, DSE and InstCombine ~0.5 s each).
void optimise_module(llvm::Module& m, llvm::TargetMachine& tm, bool slp_vectorise, bool quick = false);

// The function attribute that marks straight-line code for `quick`.
inline constexpr const char* kQuickOptimiseAttr = "taylorc-straight-line";

std::size_t count_instructions(const llvm::Module& m);

}  // namespace taylorc::llvm_backend

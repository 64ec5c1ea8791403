// The cold path, stage by stage: emit IR, verify, optimise (O3 for the
// host), generate an object file. Each call has its own LLVMContext and
// TargetMachine, so compilations may run concurrently.
#pragma once

#include <string>

#include "compiler/backend/llvm/disk_cache.hpp"
#include "compiler/backend/llvm/ir_emitter.hpp"

namespace taylorc::llvm_backend {

// Fills stats' emit/optimise/codegen times and instruction count.
DiskEntry compile_object(const LoweredModel& lowered, const ModuleSpec& spec, JitStats& stats);

// Textual IR of the module, before or after optimisation.
std::string module_text(const LoweredModel& lowered, const ModuleSpec& spec, bool optimised);

}  // namespace taylorc::llvm_backend

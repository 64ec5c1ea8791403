// Code generation: an optimised module -> a relocatable object file for the
// host, the unit the JIT links and the disk cache stores.
#pragma once

#include <string>

#include <llvm/IR/Module.h>
#include <llvm/Target/TargetMachine.h>

namespace taylorc::llvm_backend {

std::string emit_object(llvm::Module& m, llvm::TargetMachine& tm);

}  // namespace taylorc::llvm_backend

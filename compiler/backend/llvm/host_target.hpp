// The host CPU as LLVM sees it: code is generated for this machine's exact
// CPU and features (AVX2, AVX-512, FMA, ...), never a generic x86-64.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <llvm/ExecutionEngine/Orc/JITTargetMachineBuilder.h>
#include <llvm/Target/TargetMachine.h>

namespace taylorc::llvm_backend {

struct HostTarget {
  std::string triple;
  std::string cpu;                    // e.g. "znver4"
  std::vector<std::string> features;  // "+avx2", "-avx512fp16", ... sorted
  // One line naming all of it, part of every cache key (an object compiled
  // for another CPU must never be loaded here).
  std::string description() const;
};

// Initialises LLVM's native target once per process; computed once.
const HostTarget& host_target();

// Configured for the host: -O3 code generation, PIC, small code model (the
// JIT linker reaches libm through GOT/PLT entries).
llvm::orc::JITTargetMachineBuilder host_machine_builder();

// A fresh TargetMachine for one compilation (TargetMachines are not shared
// between threads). Throws CompileError.
std::unique_ptr<llvm::TargetMachine> create_host_machine();

}  // namespace taylorc::llvm_backend

#include "compiler/backend/llvm/host_target.hpp"

#include <algorithm>

#include <llvm/ADT/StringMap.h>
#include <llvm/Config/llvm-config.h>
#include <llvm/Support/TargetSelect.h>
#include <llvm/TargetParser/Host.h>

#include "compiler/backend/llvm/llvm_error.hpp"

namespace taylorc::llvm_backend {

namespace {

HostTarget detect() {
  if (llvm::InitializeNativeTarget() || llvm::InitializeNativeTargetAsmPrinter())
    throw CompileError("taylorc: LLVM backend: this LLVM build cannot generate code for the host");
  HostTarget h;
  h.triple = llvm::sys::getProcessTriple();
  h.cpu = llvm::sys::getHostCPUName().str();
  for (const auto& f : llvm::sys::getHostCPUFeatures()) {
    std::string feature(1, f.getValue() ? '+' : '-');
    feature += f.getKey().str();
    h.features.push_back(std::move(feature));
  }
  std::sort(h.features.begin(), h.features.end());
  return h;
}

}  // namespace

std::string HostTarget::description() const {
  std::string s = "llvm " LLVM_VERSION_STRING "; " + triple + "; " + cpu + ";";
  for (const auto& f : features) {
    s += ' ';
    s += f;
  }
  return s;
}

const HostTarget& host_target() {
  static const HostTarget host = detect();
  return host;
}

llvm::orc::JITTargetMachineBuilder host_machine_builder() {
  const HostTarget& h = host_target();
  llvm::orc::JITTargetMachineBuilder b{llvm::Triple(h.triple)};
  b.setCPU(h.cpu);
  b.addFeatures(h.features);
  b.setCodeGenOptLevel(llvm::CodeGenOptLevel::Aggressive);
  b.setRelocationModel(llvm::Reloc::PIC_);
  b.setCodeModel(llvm::CodeModel::Small);
  return b;
}

std::unique_ptr<llvm::TargetMachine> create_host_machine() {
  return unwrap(host_machine_builder().createTargetMachine(), "creating the host target machine");
}

}  // namespace taylorc::llvm_backend

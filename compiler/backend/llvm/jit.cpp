#include "compiler/backend/llvm/jit.hpp"

#include <llvm/ExecutionEngine/Orc/ExecutionUtils.h>
#include <llvm/ExecutionEngine/Orc/LLJIT.h>
#include <llvm/Support/MemoryBuffer.h>

#include "compiler/backend/llvm/host_target.hpp"
#include "compiler/backend/llvm/llvm_error.hpp"

namespace taylorc::llvm_backend {

LinkedObject::LinkedObject(std::unique_ptr<llvm::orc::LLJIT> jit) : jit_(std::move(jit)) {}

LinkedObject::~LinkedObject() = default;

std::unique_ptr<LinkedObject> LinkedObject::link(std::string_view object, const std::string& name) {
  host_target();  // native target initialised
  auto jit = unwrap(llvm::orc::LLJITBuilder().setJITTargetMachineBuilder(host_machine_builder()).create(),
                    "creating the JIT for " + name);
  llvm::orc::JITDylib& lib = jit->getMainJITDylib();
  lib.addGenerator(
      unwrap(llvm::orc::DynamicLibrarySearchGenerator::GetForCurrentProcess(jit->getDataLayout().getGlobalPrefix()),
             "looking up the process's symbols"));
  auto buffer = llvm::MemoryBuffer::getMemBufferCopy(llvm::StringRef(object.data(), object.size()), name);
  check(jit->addObjectFile(std::move(buffer)), "loading the object of " + name);
  return std::unique_ptr<LinkedObject>(new LinkedObject(std::move(jit)));
}

std::uintptr_t LinkedObject::address(const char* symbol) const {
  // The first look-up links the object (and resolves its libm references).
  auto addr = unwrap(jit_->lookup(symbol), std::string("linking symbol ") + symbol);
  return static_cast<std::uintptr_t>(addr.getValue());
}

}  // namespace taylorc::llvm_backend

#include "compiler/backend/llvm/codegen.hpp"

#include <llvm/IR/LegacyPassManager.h>
#include <llvm/Support/raw_ostream.h>

#include "compiler/source/diagnostic.hpp"

namespace taylorc::llvm_backend {

std::string emit_object(llvm::Module& m, llvm::TargetMachine& tm) {
  llvm::SmallVector<char, 0> buffer;
  llvm::raw_svector_ostream os(buffer);
  llvm::legacy::PassManager pm;
  if (tm.addPassesToEmitFile(pm, os, nullptr, llvm::CodeGenFileType::ObjectFile))
    throw CompileError("taylorc: LLVM backend: the target cannot emit object files");
  pm.run(m);
  return std::string(buffer.data(), buffer.size());
}

}  // namespace taylorc::llvm_backend

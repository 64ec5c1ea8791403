// An object file linked into memory with ORC LLJIT. Each compiled kernel has
// its own LLJIT instance, so its code lives exactly as long as the kernel
// and symbol names never clash between kernels.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

namespace llvm::orc {
class LLJIT;
}

namespace taylorc::llvm_backend {

class LinkedObject {
 public:
  // Links `object` (copied) for the host; undefined symbols (sin, cos, ...)
  // resolve to this process's. Throws CompileError if the object does not
  // load or link.
  static std::unique_ptr<LinkedObject> link(std::string_view object, const std::string& name);
  ~LinkedObject();
  LinkedObject(const LinkedObject&) = delete;
  LinkedObject& operator=(const LinkedObject&) = delete;

  // The address of a defined symbol; throws CompileError if absent.
  std::uintptr_t address(const char* symbol) const;

 private:
  explicit LinkedObject(std::unique_ptr<llvm::orc::LLJIT> jit);
  std::unique_ptr<llvm::orc::LLJIT> jit_;
};

}  // namespace taylorc::llvm_backend

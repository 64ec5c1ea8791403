// llvm::Error / llvm::Expected -> taylorc::CompileError, so that LLVM
// failures reach the user as messages, never as aborts (an unchecked
// llvm::Error aborts the process).
#pragma once

#include <string>
#include <utility>

#include <llvm/Support/Error.h>

#include "compiler/source/diagnostic.hpp"

namespace taylorc::llvm_backend {

inline void check(llvm::Error err, const std::string& doing) {
  if (err) throw CompileError("taylorc: LLVM backend: " + doing + ": " + llvm::toString(std::move(err)));
}

template <class T>
T unwrap(llvm::Expected<T> value, const std::string& doing) {
  if (!value) check(value.takeError(), doing);
  return std::move(*value);
}

}  // namespace taylorc::llvm_backend

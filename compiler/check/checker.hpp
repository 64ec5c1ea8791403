// The checker: a parsed program -> the checked model.
#pragma once

#include "compiler/check/program.hpp"
#include "compiler/model/model.hpp"

namespace taylorc::check {

// Resolves names, folds constants, orders and inlines lets, and checks every
// rule of the language. Throws CompileError at the first error.
model::Model check_program(const Program& program);

}  // namespace taylorc::check

// Test helper: model expressions as compact prefix text, e.g.
// "(sub (neg (pow x 2)) p0)", so tests can state a tree in one line.
#pragma once

#include <string>

#include "compiler/model/model.hpp"

namespace taylorc::test {

std::string expr_text(const model::Model& m, const model::ExprPtr& e);

}  // namespace taylorc::test

// Forward-mode differentiation of the checked model's expressions: the
// directional derivative D(e) = sum_k e_{x_k} dx_k + sum_p e_p dp + e_t dt
// for a given seed (dx_k, dp, dt as expressions), built from the same
// shared nodes, so that lowering's hash-consing makes one CSE'd DAG of the
// model and all its derivatives.
#pragma once

#include <unordered_map>
#include <vector>

#include "compiler/model/model.hpp"

namespace taylorc::sensitivity {

// The tangent of each input; a null pointer is zero.
struct Seed {
  std::vector<model::ExprPtr> states;  // per state
  std::vector<model::ExprPtr> params;  // per flattened parameter
  model::ExprPtr time;
  // Per table of the model: the table T_y(u) = dT(u)/dy (y one of its knot
  // values) added by the augmentation, -1 where the direction is not one of
  // this table's knot values (absent: none).
  std::vector<int> table_nodes;
};

class Differentiator {
 public:
  Differentiator(const model::Model& m, Seed seed) : model_(m), seed_(std::move(seed)) {}

  // D(e); null where it is identically zero. Piecewise definitions are
  // differentiated branch by branch (the same regions), tables by their
  // cubic's derivative (plus the knot-value table T_y where seeded).
  // Memoised per node.
  model::ExprPtr derivative(const model::ExprPtr& e);
  // D(e), a zero as the constant 0.
  model::ExprPtr derivative_or_zero(const model::ExprPtr& e);

 private:
  model::ExprPtr uncached(const model::Expr& e, const model::ExprPtr& self);

  const model::Model& model_;
  Seed seed_;
  std::unordered_map<const model::Expr*, model::ExprPtr> memo_;
};

// Expression builders that fold zeros, ones and constants.
namespace build {
model::ExprPtr constant(double v);
model::ExprPtr state(int i);
model::ExprPtr add(const model::ExprPtr& a, const model::ExprPtr& b);  // null operands are zero
model::ExprPtr sub(const model::ExprPtr& a, const model::ExprPtr& b);
model::ExprPtr mul(const model::ExprPtr& a, const model::ExprPtr& b);
model::ExprPtr div(const model::ExprPtr& a, const model::ExprPtr& b);  // b not null
model::ExprPtr neg(const model::ExprPtr& a);
model::ExprPtr call(model::Func f, std::vector<model::ExprPtr> args, double exponent = 0.0);
}  // namespace build

}  // namespace taylorc::sensitivity

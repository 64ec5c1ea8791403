// Branch guards (AuxVar::guard) in both JIT shapes: a row that feeds only one
// piecewise branch is computed only while that branch is active. Its tape
// cells are then left untouched (checked with a sentinel), and every row that
// is specified agrees with the interpreter bit for bit, with the branch
// active and inactive.
#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

#include "compiler/backend/interp/interpreter.hpp"
#include "compiler/backend/llvm/jit_api.hpp"
#include "compiler/check/load.hpp"
#include "compiler/decompose/decomposition.hpp"
#include "jit_test_support.hpp"

namespace taylorc {
namespace {

// Three branches of several rows each (exp/sin, sqrt/div/cos, log/atan/mul).
const char* kGuardedModel = R"(model guarded
param a = 0.7
state x = 0.3
state y = 1.2
let f = piecewise(x) {
    < 0.0 : exp(x) * sin(y) + x * x
    < 1.0 : sqrt(1 + y * y) / (2 + cos(x * y))
    else  : log(2 + x) * atan(y) - a * x * y
}
der x = y
der y = -f * x + 0.1 * y
)";

constexpr double kSentinel = 12345.678;

// The tape of kernel k at order `order`, every cell but the states' order 0
// first set to the sentinel.
std::vector<double> sentinel_tape(const Kernel<double>& k, int order, const test::Inputs<double>& inputs) {
  const KernelInfo& info = k.info();
  const auto stride = static_cast<std::size_t>(order + 1);
  std::vector<double> x(static_cast<std::size_t>(info.n_states));
  k.initial_state(inputs.params.data(), x.data());
  std::vector<double> tape(static_cast<std::size_t>(info.n_vars) * stride, kSentinel);
  for (std::size_t i = 0; i < x.size(); ++i) tape[i * stride] = x[i];
  k.jet(tape.data(), order, inputs.step(0.375));
  return tape;
}

struct GuardCheck {
  int skipped_rows = 0;    // guarded rows of inactive branches (all cells untouched)
  int compared_rows = 0;   // rows compared with the interpreter
  int guarded_active = 0;  // guarded rows of the active branches among them
};

// Runs the JIT and the interpreter with `inputs`, checks that the rows of
// inactive branches are untouched by both and that all other rows agree bit
// for bit (NaN equals NaN).
GuardCheck check_guards(const Decomposition& d, const Kernel<double>& jit, const Kernel<double>& ref, int order,
                        const test::Inputs<double>& inputs, const std::string& what) {
  const auto a = sentinel_tape(jit, order, inputs);
  const auto b = sentinel_tape(ref, order, inputs);
  const auto stride = static_cast<std::size_t>(order + 1);
  GuardCheck c;
  for (int v = 0; v < d.n_vars(); ++v) {
    const bool guarded = v >= d.n_states && d.var(v).guard >= 0;
    const bool inactive = guarded && inputs.branches[static_cast<std::size_t>(d.var(v).guard)] != d.var(v).guard_branch;
    for (std::size_t k = 0; k < stride; ++k) {
      const std::size_t i = static_cast<std::size_t>(v) * stride + k;
      if (inactive) {
        EXPECT_EQ(a[i], kSentinel) << what << ": u" << v << " order " << k << " computed in an inactive branch";
        EXPECT_EQ(b[i], kSentinel) << what << ": interpreter computed u" << v << " order " << k;
      } else {
        const bool both_nan = std::isnan(a[i]) && std::isnan(b[i]);
        EXPECT_TRUE(a[i] == b[i] || both_nan)
            << what << ": u" << v << " order " << k << ": jit " << a[i] << " interpreter " << b[i];
        EXPECT_NE(b[i], kSentinel) << what << ": u" << v << " order " << k << " not computed";
      }
    }
    c.skipped_rows += inactive ? 1 : 0;
    c.compared_rows += inactive ? 0 : 1;
    c.guarded_active += guarded && !inactive ? 1 : 0;
  }
  return c;
}

TEST(JitBranchGuards, SmallModelEveryBranchBothShapes) {
  const model::Model m = load_model_string(kGuardedModel, "guarded.ode");
  const LoweredModel lowered = decompose(m);
  const Decomposition& d = lowered.dynamics;
  std::vector<int> guarded_per_branch(3, 0);
  for (const AuxVar& a : d.aux)
    if (a.guard == 0) ++guarded_per_branch[static_cast<std::size_t>(a.guard_branch)];
  for (int n : guarded_per_branch) ASSERT_GE(n, 3) << "every branch should have several guarded rows";

  const auto ref = make_interpreter<double>(m);
  const int order = 12;
  for (JitShape shape : {JitShape::Unrolled, JitShape::Compact}) {
    const auto jit = jit_compile(m, test::memory_only(shape, order));
    test::Inputs<double> inputs(jit->info());
    ASSERT_EQ(inputs.branches.size(), 1u);
    for (std::int32_t branch = 0; branch < 3; ++branch) {
      inputs.branches[0] = branch;
      const std::string what = std::string(to_string(shape)) + " branch " + std::to_string(branch);
      const GuardCheck c = check_guards(d, *jit, *ref, order, inputs, what);
      int inactive = 0;
      for (int j = 0; j < 3; ++j) inactive += j == branch ? 0 : guarded_per_branch[static_cast<std::size_t>(j)];
      EXPECT_EQ(c.skipped_rows, inactive) << what;
      EXPECT_EQ(c.guarded_active, guarded_per_branch[static_cast<std::size_t>(branch)]) << what;
    }
    // The compact code serves other orders (the unrolled kernel through its
    // compact fallback).
    inputs.branches[0] = 1;
    check_guards(d, *jit, *ref, 5, inputs, std::string(to_string(shape)) + " order 5");
  }
}

TEST(JitBranchGuards, HorusSettledAndShiftedBranches) {
  const model::Model m = load_model_file(test::model_path("horus"));
  const LoweredModel lowered = decompose(m);
  const Decomposition& d = lowered.dynamics;
  const auto ref = make_interpreter<double>(m);
  const int order = 11;
  for (JitShape shape : {JitShape::Unrolled, JitShape::Compact}) {
    const auto jit = jit_compile(m, test::memory_only(shape, order));
    const KernelInfo& info = jit->info();
    ASSERT_GT(info.n_piecewise, 0);
    const test::Inputs<double> settled = test::settled_inputs<double>(*ref, 0.375);
    // The branches the initial state selects, then every definition moved to
    // other branches (formulas outside their range may give NaN: compared as
    // equal when both are NaN).
    for (int shift = 0; shift < 4; ++shift) {
      test::Inputs<double> inputs = settled;
      for (std::size_t p = 0; p < inputs.branches.size(); ++p) {
        const auto n = static_cast<std::int32_t>(info.piecewise[p].breakpoints.size() + 1);
        inputs.branches[p] = (settled.branches[p] + shift * 5) % n;
      }
      const std::string what = std::string(to_string(shape)) + " shift " + std::to_string(shift);
      const GuardCheck c = check_guards(d, *jit, *ref, order, inputs, what);
      EXPECT_GT(c.skipped_rows, 50) << what << ": HORUS has many rows of inactive atmosphere/Mach branches";
      EXPECT_GT(c.compared_rows, 200) << what;
    }
  }
}

}  // namespace
}  // namespace taylorc

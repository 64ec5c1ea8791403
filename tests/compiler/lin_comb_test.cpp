// n-ary linear-combination rows (AuxOp::LinComb, compiler/lower/lin_comb.cpp):
// which chains become one row, that shared rows stay rows (CSE is not
// undone), and that the folded decomposition computes the same coefficients
// as the binary chain bit for bit (the interpreter, the oracle of every
// backend, on both decompositions).
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "bench/nbody_model.hpp"
#include "compiler/backend/interp/interpreter.hpp"
#include "compiler/backend/kernel_info.hpp"
#include "compiler/check/load.hpp"
#include "compiler/decompose/decomposition.hpp"
#include "tests/compiler/kernel_tapes.hpp"

namespace taylorc {
namespace {

Decomposition dynamics(const std::string& text) { return decompose(load_model_string(text, "test.ode")).dynamics; }

int count(const Decomposition& d, AuxOp op) {
  return static_cast<int>(std::count_if(d.aux.begin(), d.aux.end(), [&](const AuxVar& a) { return a.op == op; }));
}

const AuxVar& lin_comb(const Decomposition& d) {
  const auto it = std::find_if(d.aux.begin(), d.aux.end(), [](const AuxVar& a) { return a.op == AuxOp::LinComb; });
  if (it == d.aux.end()) throw std::logic_error("no LinComb row:\n" + to_string(d));
  return *it;
}

TEST(LinComb, ChainWithScalarsAndMultiplesIsOneRow) {
  const auto d = dynamics(
      "model lin\nparam p = 0.7\nstate x = 1\nstate y = 2\n"
      "der x = x - 0.5 * y - t / 3 + 2 - p * x\nder y = x\n");
  // One row instead of Sub, MulScalar, Sub, MulScalar, AddScalar, MulScalar, Sub.
  EXPECT_EQ(count(d, AuxOp::LinComb), 1) << to_string(d);
  EXPECT_EQ(count(d, AuxOp::Sub) + count(d, AuxOp::MulScalar) + count(d, AuxOp::AddScalar), 0) << to_string(d);
  const AuxVar& a = lin_comb(d);
  ASSERT_EQ(a.terms.size(), 5u) << to_string(d);
  // x, - 0.5 y, - (1/3) t, + 2, - p x: in the order the chain added them.
  EXPECT_EQ(a.terms[0].var, 0);
  EXPECT_FALSE(a.terms[0].negate || a.terms[0].scaled);
  EXPECT_EQ(a.terms[1].var, 1);
  EXPECT_TRUE(a.terms[1].negate && a.terms[1].scaled);
  EXPECT_EQ(a.terms[1].scalar.value, 0.5);
  EXPECT_TRUE(a.terms[2].negate && a.terms[2].scaled && a.terms[2].scalar.reciprocal);
  EXPECT_EQ(d.var(a.terms[2].var).op, AuxOp::Time);
  EXPECT_EQ(a.terms[3].var, -1);
  EXPECT_FALSE(a.terms[3].negate);
  EXPECT_EQ(a.terms[3].scalar.value, 2.0);
  EXPECT_EQ(a.terms[4].var, 0);
  EXPECT_TRUE(a.terms[4].negate && a.terms[4].scaled);
  EXPECT_EQ(a.terms[4].scalar.kind, Scalar::Kind::Param);
  EXPECT_EQ(a.args, (std::vector<int>{0, 1, a.terms[2].var, 0}));
}

TEST(LinComb, SharedPartialSumStaysARow) {
  const auto d = dynamics(
      "model shared\nstate x = 1\nstate y = 2\nlet s = x + y\n"
      "der x = s + x * y + 1\nder y = s - y\n");
  // s feeds two rows: it stays an Add; der x is s + xy + 1, der y stays binary.
  EXPECT_EQ(count(d, AuxOp::Add), 1) << to_string(d);
  EXPECT_EQ(count(d, AuxOp::Sub), 1) << to_string(d);
  const AuxVar& a = lin_comb(d);
  ASSERT_EQ(a.terms.size(), 3u) << to_string(d);
  EXPECT_EQ(d.var(a.terms[0].var).op, AuxOp::Add);
}

TEST(LinComb, NegatedPartialSumsAreNotFolded) {
  // x - (y + z) and -(x + y) + z differ from -y - z + x and -x - y + z in
  // the sign of a zero: the inner sum stays a row.
  const auto d = dynamics(
      "model signs\nstate x = 1\nstate y = 2\nstate z = 3\n"
      "der x = x - (y + z * y)\nder y = -(x + y) + z\nder z = 1 - (x + y)\n");
  EXPECT_EQ(count(d, AuxOp::LinComb), 0) << to_string(d);
}

TEST(LinComb, ShortChainsStayBinary) {
  const auto d = dynamics("model short\nstate x = 1\nstate y = 2\nder x = x + y\nder y = 2 * x - y\n");
  EXPECT_EQ(count(d, AuxOp::LinComb), 0) << to_string(d);
}

TEST(LinComb, EventFunctionsKeepTheirTwoTerms) {
  const auto d = dynamics(
      "model ev\nstate x = 1\nstate y = 2\nder x = y\nder y = -x\n"
      "event hit: x + y + x * y - 1 down -> stop\n");
  ASSERT_EQ(d.event_var.size(), 1u);
  EXPECT_EQ(d.var(d.event_var[0]).op, AuxOp::SubScalar) << to_string(d);
  EXPECT_EQ(d.var(d.var(d.event_var[0]).args[0]).op, AuxOp::LinComb) << to_string(d);
}

TEST(LinComb, NBodyAccelerationIsOneRowPerComponent) {
  const auto d = decompose(load_model_string(bench::nbody_model(5).model, "nbody.ode")).dynamics;
  // 5 bodies x 3 components, each a sum of 4 terms (the factor G = 1
  // folds), and per pair of bodies dx^2 + dy^2 + dz^2.
  int accelerations = 0, distances = 0;
  for (const AuxVar& a : d.aux) {
    if (a.op != AuxOp::LinComb) continue;
    accelerations += a.terms.size() == 4 ? 1 : 0;
    distances += a.terms.size() == 3 ? 1 : 0;
  }
  EXPECT_EQ(accelerations, 15) << to_string(d);
  EXPECT_EQ(distances, 10) << to_string(d);
  EXPECT_EQ(count(d, AuxOp::LinComb), 25) << to_string(d);
  EXPECT_EQ(count(d, AuxOp::Add), 0) << to_string(d);
}

// The folded and the binary decomposition's tapes agree on every row both
// have a name for (states, derivatives, outputs, events), bit for bit.
template <class T>
void same_coefficients(const model::Model& m) {
  auto kernel = [&](bool fold) {
    LoweredModel lowered = decompose(m, fold);
    KernelInfo info = make_kernel_info(m, lowered.dynamics);
    return InterpretedKernel<T>(std::move(lowered), std::move(info));
  };
  const auto folded = kernel(true);
  const auto binary = kernel(false);
  ASSERT_LT(folded.info().n_vars, binary.info().n_vars) << "nothing folded";
  const int order = 20;
  for (int branch : {0, 1}) {
    const auto a = kernel_tapes::tape_of<T>(folded, order, T(0.375), branch);
    const auto b = kernel_tapes::tape_of<T>(binary, order, T(0.375), branch);
    auto rows = [](const KernelInfo& info) {
      std::vector<int> r;
      for (int v = 0; v < info.n_states; ++v) r.push_back(v);
      r.insert(r.end(), info.der_var.begin(), info.der_var.end());
      r.insert(r.end(), info.output_var.begin(), info.output_var.end());
      for (const auto& e : info.events) r.push_back(e.var);
      return r;
    };
    const auto ra = rows(folded.info()), rb = rows(binary.info());
    ASSERT_EQ(ra.size(), rb.size());
    std::size_t differ = 0;
    for (std::size_t i = 0; i < ra.size(); ++i)
      for (int k = 0; k <= order; ++k) {
        const T x = a[static_cast<std::size_t>(ra[i] * (order + 1) + k)];
        const T y = b[static_cast<std::size_t>(rb[i] * (order + 1) + k)];
        differ += x == y || (x != x && y != y) ? 0u : 1u;
      }
    EXPECT_EQ(differ, 0u) << "branch " << branch;
  }
}

TEST(LinComb, SameCoefficientsAsTheBinaryChainHorus) {
  const auto m = load_model_file(std::string(TAYLORC_MODELS_DIR) + "/horus.ode");
  same_coefficients<double>(m);
  same_coefficients<long double>(m);
}

TEST(LinComb, SameCoefficientsAsTheBinaryChainNBody) {
  same_coefficients<double>(load_model_string(bench::nbody_model(6).model, "nbody.ode"));
}

TEST(LinComb, SameCoefficientsAsTheBinaryChainWithScalars) {
  const auto m = load_model_string(
      "model lin\nparam p = 0.7\nstate x = 0.4\nstate y = 0.6\n"
      "der x = x - 0.5 * y - t / 3 + 2 - p * x\nder y = -x + 0.25 * y - (x - 3 * y) * y + p\n"
      "output o = 1 - x - y - x * y + p\n",
      "lin.ode");
  same_coefficients<double>(m);
#ifdef TAYLORC_HAS_FLOAT128  // GCC only (runtime/kernel/scalar_math.hpp)
  same_coefficients<__float128>(m);
#endif
}

}  // namespace
}  // namespace taylorc

// A batch kernel of any backend against the batch interpreter (the oracle),
// bit for bit, at orders 0, 5 and 19 (or the orders given): every row each
// lane computes.
#pragma once

#include <gtest/gtest.h>

#include <initializer_list>
#include <string>

#include "compiler/backend/interp/batch_interpreter.hpp"
#include "tests/batch/batch_inputs.hpp"

namespace taylorc::batch_test {

inline void expect_matches_batch_interpreter(const BatchKernel<double>& kernel, const model::Model& m, Branches mode,
                                             std::initializer_list<int> orders = {0, 5, 19}) {
  const auto interp = make_batch_interpreter<double>(m, kernel.width());
  const auto& scalar = dynamic_cast<const InterpretedKernel<double>&>(interp->scalar());
  const Decomposition& d = scalar.lowered().dynamics;
  const KernelInfo& info = interp->info();
  const int w = kernel.width();
  for (const int order : orders) {
    SCOPED_TRACE(m.name + " W=" + std::to_string(w) + " order " + std::to_string(order));
    Batch a(scalar, w, order, 7 + static_cast<unsigned>(order), mode);
    Batch b(scalar, w, order, 7 + static_cast<unsigned>(order), mode);
    kernel.jet(a.tape.data(), order, a.in);
    interp->jet(b.tape.data(), order, b.in);
    Comparison c;
    for (int j = 0; j < w; ++j)
      ASSERT_TRUE(c.lane(d, a.lanes[static_cast<std::size_t>(j)].branches, a.tape, order, w, j,
                         [&](int v, int k) { return b.tape[batch_index(v, k, order, w, j)]; }));
    EXPECT_GE(2 * c.compared, w * info.n_vars * (order + 1));
    EXPECT_LT(c.nans, c.compared / 10 + 1) << "the inputs make the test vacuous";
  }
}

}  // namespace taylorc::batch_test

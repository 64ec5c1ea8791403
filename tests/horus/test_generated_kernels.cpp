// The HORUS models' generated C++ (straight-line at the reentry app's
// automatic orders, models/CMakeLists.txt) against the interpreter: the same
// decomposition in the same operation order, so bit for bit.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <memory>
#include <string>

#include "compiler/backend/interp/interpreter.hpp"
#include "compiler/check/load.hpp"
#include "model_horus/horus.hpp"
#include "model_horus_wind/horus_wind.hpp"
#include "tests/compiler/kernel_tapes.hpp"

namespace taylorc {
namespace {

using kernel_tapes::mismatches;
using kernel_tapes::promised_cells;
using kernel_tapes::tape_of;
using Factory = std::function<std::unique_ptr<Kernel<double>>()>;

// HORUS at the orders of its straight-line double kernels (models/CMakeLists.txt:
// 7, 8, 10, 11, 13 expanded, 15, 18 with their sums as loops) and runtime orders around
// them: the split straight-line forms of big models.
TEST(HorusGeneratedKernel, AgreesBitwiseWithInterpreter) {
  const std::vector<std::pair<std::string, Factory>> models = {
      {"horus", [] { return generated::horus::make_kernel<double>(); }},
      {"horus_wind", [] { return generated::horus_wind::make_kernel<double>(); }},
  };
  for (const auto& [name, factory] : models) {
    SCOPED_TRACE(name);
    const auto compiled = factory();
    const auto interpreted =
        make_interpreter<double>(load_model_file(std::string(TAYLORC_MODELS_DIR) + "/" + name + ".ode"));
    for (int branch : {0, 1})
      for (int order : {7, 8, 9, 10, 11, 12, 13, 15, 18}) {
        const auto ta = tape_of<double>(*compiled, order, 12.5, branch);
        const auto tb = tape_of<double>(*interpreted, order, 12.5, branch);
        ASSERT_EQ(ta.size(), tb.size());
        // The straight-line orders keep rows nothing reads back in locals
        // only: the cells the kernel promises there, every cell elsewhere.
        const bool straight = order != 9 && order != 12;  // 9, 12: the loop form
        if (straight) EXPECT_EQ(mismatches(ta, tb, promised_cells(compiled->info(), order)), 0u) << "order " << order;
        else EXPECT_EQ(mismatches(ta, tb), 0u) << "order " << order;
        // Not a comparison of NaNs only (rows of branches that do not fit
        // the initial altitude are NaN): a quarter of the cells are numbers.
        std::size_t finite = 0;
        for (double c : ta) finite += std::isfinite(c) ? 1u : 0u;
        EXPECT_GT(finite, ta.size() / 4) << "order " << order;
      }
  }
}

}  // namespace
}  // namespace taylorc

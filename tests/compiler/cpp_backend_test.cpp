// The generated C++ (built by taylorc_add_model at build time) against the
// interpreter: the same decomposition executed in the same operation order,
// so the coefficients must agree bit for bit, in every scalar type.
#include <gtest/gtest.h>

#include <functional>
#include <memory>
#include <type_traits>

#include "compiler/backend/interp/interpreter.hpp"
#include "compiler/check/load.hpp"
#include "model_ball/ball.hpp"
#include "model_example13/example13.hpp"
#include "model_functions/functions.hpp"
#include "model_kepler/kepler.hpp"
#include "model_lotka_volterra/lotka_volterra.hpp"
#include "model_pendulum/pendulum.hpp"
#include "tests/compiler/kernel_tapes.hpp"

namespace taylorc {
namespace {

using kernel_tapes::Inputs;
using kernel_tapes::mismatches;
using kernel_tapes::promised_cells;
using kernel_tapes::tape_of;

template <class T>
using Factory = std::function<std::unique_ptr<Kernel<T>>()>;

template <class T>
std::vector<std::pair<std::string, Factory<T>>> generated() {
  return {
      {"example13", [] { return generated::example13::make_kernel<T>(); }},
      {"kepler", [] { return generated::kepler::make_kernel<T>(); }},
      {"pendulum", [] { return generated::pendulum::make_kernel<T>(); }},
      {"lotka_volterra", [] { return generated::lotka_volterra::make_kernel<T>(); }},
      {"functions", [] { return generated::functions::make_kernel<T>(); }},
      {"ball", [] { return generated::ball::make_kernel<T>(); }},
  };
}

template <class T>
std::vector<T> actions_of(const Kernel<T>& k) {
  const KernelInfo& info = k.info();
  const Inputs<T> inputs(info, 1);
  std::vector<T> x(static_cast<std::size_t>(info.n_states), T(0.75));
  std::vector<T> out(static_cast<std::size_t>(info.n_action_values));
  k.action_values(x.data(), inputs.at(T(0.5)), out.data());
  return out;
}

template <class T>
void agree_bitwise() {
  for (const auto& [name, factory] : generated<T>()) {
    SCOPED_TRACE(name);
    const auto compiled = factory();
    const auto interpreted =
        make_interpreter<T>(load_model_file(std::string(TAYLORC_MODELS_DIR) + "/" + name + ".ode"));
    const KernelInfo& a = compiled->info();
    const KernelInfo& b = interpreted->info();
    EXPECT_EQ(a.state_names, b.state_names);
    EXPECT_EQ(a.der_var, b.der_var);
    EXPECT_EQ(a.output_var, b.output_var);
    EXPECT_EQ(a.default_params, b.default_params);
    EXPECT_EQ(a.n_action_values, b.n_action_values);
    ASSERT_EQ(a.events.size(), b.events.size());
    for (std::size_t i = 0; i < a.events.size(); ++i) {
      EXPECT_EQ(a.events[i].name, b.events[i].name);
      EXPECT_EQ(a.events[i].var, b.events[i].var);
      EXPECT_EQ(a.events[i].direction, b.events[i].direction);
      EXPECT_EQ(a.events[i].actions.size(), b.events[i].actions.size());
    }
    ASSERT_EQ(a.piecewise.size(), b.piecewise.size());
    for (std::size_t i = 0; i < a.piecewise.size(); ++i) {
      EXPECT_EQ(a.piecewise[i].arg_var, b.piecewise[i].arg_var);
      EXPECT_EQ(a.piecewise[i].breakpoints, b.piecewise[i].breakpoints);
    }
    EXPECT_TRUE(actions_of<T>(*compiled) == actions_of<T>(*interpreted));
    for (int branch : {0, 1})
      for (int order : {0, 1, 5, 12, 30}) {  // 5, 12, 30: the straight-line kernels (models/CMakeLists.txt)
        const auto ta = tape_of<T>(*compiled, order, T(0.375), branch);
        const auto tb = tape_of<T>(*interpreted, order, T(0.375), branch);
        ASSERT_EQ(ta.size(), tb.size());
        // (Straight-line orders: the cells the kernel promises, the other rows
        // live in locals; the loop form's orders: every cell.)
        if (std::is_same_v<T, double> && order >= 5)
          EXPECT_EQ(mismatches(ta, tb, promised_cells(compiled->info(), order)), 0u) << "order " << order;
        else EXPECT_EQ(mismatches(ta, tb), 0u) << "order " << order;
      }
  }
}

TEST(CppBackend, AgreesBitwiseWithInterpreterDouble) { agree_bitwise<double>(); }
TEST(CppBackend, AgreesBitwiseWithInterpreterLongDouble) { agree_bitwise<long double>(); }
#ifdef TAYLORC_HAS_FLOAT128
TEST(CppBackend, AgreesBitwiseWithInterpreterFloat128) { agree_bitwise<__float128>(); }
#endif

}  // namespace
}  // namespace taylorc

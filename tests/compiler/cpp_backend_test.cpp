// The generated C++ (built by taylorc_add_model at build time) against the
// interpreter: the same decomposition executed in the same operation order,
// so the coefficients must agree bit for bit, in every scalar type.
#include <gtest/gtest.h>

#include <functional>
#include <memory>

#include "compiler/backend/interp/interpreter.hpp"
#include "compiler/check/load.hpp"
#include "model_example13/example13.hpp"
#include "model_functions/functions.hpp"
#include "model_kepler/kepler.hpp"
#include "model_lotka_volterra/lotka_volterra.hpp"
#include "model_pendulum/pendulum.hpp"

namespace taylorc {
namespace {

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
  };
}

template <class T>
std::vector<T> tape_of(const Kernel<T>& k, int order, T t) {
  const KernelInfo& info = k.info();
  std::vector<T> params(info.default_params.begin(), info.default_params.end());
  std::vector<T> modes(info.default_modes.begin(), info.default_modes.end());
  std::vector<T> x(static_cast<std::size_t>(info.n_states));
  k.initial_state(params.data(), x.data());
  std::vector<T> tape(static_cast<std::size_t>(info.n_vars * (order + 1)), T(-1));
  for (int i = 0; i < info.n_states; ++i) tape[static_cast<std::size_t>(i * (order + 1))] = x[static_cast<std::size_t>(i)];
  StepInputs<T> in;
  in.t = t;
  in.params = params.data();
  in.modes = modes.data();
  k.jet(tape.data(), order, in);
  return tape;
}

template <class T>
void agree_bitwise() {
  for (const auto& [name, factory] : generated<T>()) {
    SCOPED_TRACE(name);
    const auto compiled = factory();
    const auto interpreted = make_interpreter<T>(load_model_file(std::string(TAYLORC_MODELS_DIR) + "/" + name + ".ode"));
    const KernelInfo& a = compiled->info();
    const KernelInfo& b = interpreted->info();
    EXPECT_EQ(a.state_names, b.state_names);
    EXPECT_EQ(a.der_var, b.der_var);
    EXPECT_EQ(a.output_var, b.output_var);
    EXPECT_EQ(a.default_params, b.default_params);
    for (int order : {0, 1, 5, 30}) {
      const auto ta = tape_of<T>(*compiled, order, T(0.375));
      const auto tb = tape_of<T>(*interpreted, order, T(0.375));
      ASSERT_EQ(ta.size(), tb.size());
      // Value equality (long double's padding bytes are not part of the value).
      std::size_t mismatches = 0;
      for (std::size_t i = 0; i < ta.size(); ++i) mismatches += ta[i] == tb[i] ? 0u : 1u;
      EXPECT_EQ(mismatches, 0u) << "order " << order;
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

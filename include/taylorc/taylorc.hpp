// taylorc's public C++ API in one header (docs/cmake.md).
//
//   find_package(taylorc 0.1 REQUIRED)
//   taylorc_add_model(my_model my_model.ode)         # generated at build time
//   target_link_libraries(app PRIVATE my_model)      # + taylorc::jit for the JIT
//
//   #include <taylorc/taylorc.hpp>
//   #include "my_model/my_model.hpp"
//   auto k = taylorc::generated::my_model::make_kernel<double>();
//   taylorc::TaylorIntegrator<double> ti(*k, opts);
//
// What it declares and which target defines it:
//   taylorc::runtime   the kernel ABI, TaylorIntegrator and TaylorOptions,
//                      events (G-stop), tables, RKF5(6) and boost::odeint
//   taylorc::compiler  load_model_file/string (the checked model, CompileError
//                      with file:line:col and a caret), the interpreter
//   taylorc::jit       jit_compile*, the LLVM ORC JIT backend
// Headers are found as "runtime/...", "compiler/..." under include/taylorc.
#pragma once

#include "runtime/kernel/kernel.hpp"
#include "runtime/kernel/scalar_math.hpp"

#include "runtime/events/event_options.hpp"
#include "runtime/integrator/taylor_integrator.hpp"
#include "runtime/integrator/taylor_options.hpp"

#include "runtime/tables/table.hpp"
#include "runtime/tables/table_builders.hpp"
#include "runtime/tables/table_csv.hpp"

#include "runtime/rk/odeint_adapter.hpp"
#include "runtime/rk/rk_options.hpp"
#include "runtime/rk/rkf_integrator.hpp"

#include "compiler/backend/interp/interpreter.hpp"
#include "compiler/check/load.hpp"
#include "compiler/source/diagnostic.hpp"

#include "compiler/backend/llvm/jit_api.hpp"
#include "compiler/backend/llvm/jit_options.hpp"

# compiler: source text -> AST -> checked model -> decomposition -> backends.
# Each stage lives in its own folder; one library target.
add_library(compiler
  source/diagnostic.cpp
  # parse/ and check/: front end
  parse/grammar.cpp
  parse/handlers.cpp
  parse/parser.cpp
  parse/prescan.cpp
  check/checker.cpp
  check/expr_builder.cpp
  check/fold.cpp
  check/functions.cpp
  check/imports.cpp
  check/load.cpp
  check/order.cpp
  check/piecewise_list.cpp
  check/scope.cpp
  # lower/, decompose/: decomposition
  lower/dag.cpp
  lower/lower.cpp
  lower/products.cpp
  lower/lin_comb.cpp
  decompose/decompose.cpp
  decompose/verify.cpp
  decompose/branch_guards.cpp
  # sensitivity/: the augmented model of first-order sensitivities
  sensitivity/differentiate.cpp
  sensitivity/augment.cpp
  # backend/: executors of one decomposition
  backend/kernel_info.cpp
  backend/interp/interpreter.cpp
  backend/interp/batch_interpreter.cpp
  backend/cpp/emit_cpp.cpp
  backend/cpp/straight_line.cpp
  backend/cpp/batch_emit_cpp.cpp
)
target_include_directories(compiler PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:include/taylorc>)
add_library(taylorc::compiler ALIAS compiler)
target_link_libraries(compiler PUBLIC runtime Boost::boost)
taylorc_warnings(compiler)
add_subdirectory(backend/llvm)

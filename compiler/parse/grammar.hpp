// The .ode grammar, declared here, defined in grammar_def.hpp and
// instantiated once in grammar.cpp (the X3 declare/define/instantiate split:
// only grammar.cpp pays the template cost).
#pragma once

#include <vector>

#include "compiler/ast/ast.hpp"
#include "compiler/parse/config.hpp"

namespace taylorc::parse {

namespace grammar {
struct module_class;
using module_type = x3::rule<module_class, std::vector<ast::Declaration>>;
BOOST_SPIRIT_DECLARE(module_type)
}  // namespace grammar

// The whole file: declarations up to the end of the input. Throws
// CompileError on the first syntax error.
const grammar::module_type& module_rule();

}  // namespace taylorc::parse

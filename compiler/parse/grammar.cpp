// The one translation unit that instantiates the grammar.
#include "compiler/parse/grammar_def.hpp"

namespace taylorc::parse {

namespace grammar {
BOOST_SPIRIT_INSTANTIATE(module_type, iterator_type, context_type)
}  // namespace grammar

const grammar::module_type& module_rule() { return grammar::top; }

}  // namespace taylorc::parse

// Types shared by the grammar's definition, its instantiation and the parser:
// the iterator and the context every rule is instantiated for.
#pragma once

#include <boost/spirit/home/x3.hpp>
#include <boost/spirit/home/x3/support/ast/position_tagged.hpp>

#include "compiler/source/diagnostic.hpp"

namespace taylorc::parse {

namespace x3 = boost::spirit::x3;

// What the rules' handlers need: the file (for error locations) and the
// start of its text (to turn iterators into byte offsets).
struct ParseState {
  SourceFilePtr file;
  const char* begin = nullptr;
};
struct parse_state_tag;

using iterator_type = const char*;
using context_type = x3::context<parse_state_tag, ParseState, x3::unused_type>;

}  // namespace taylorc::parse

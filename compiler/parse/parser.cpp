#include "compiler/parse/parser.hpp"

#include "compiler/parse/grammar.hpp"
#include "compiler/parse/prescan.hpp"

namespace taylorc::parse {

ast::Module parse(const SourceFilePtr& file) {
  check_text(file);
  check_nesting(file);

  ParseState state{file, file->text().data()};
  iterator_type first = state.begin;
  const iterator_type last = state.begin + file->text().size();
  ast::Module module;
  // The top rule expects the end of the input, so it either consumes all of
  // it or throws a diagnostic; a plain failure would be a grammar bug.
  const bool ok = x3::parse(first, last, x3::with<parse_state_tag>(state)[module_rule()], module.declarations);
  if (!ok || first != last)
    throw CompileError(SourceLoc{file, static_cast<std::size_t>(first - state.begin)}, "expecting a declaration");
  return module;
}

}  // namespace taylorc::parse

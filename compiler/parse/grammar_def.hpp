// The .ode grammar (definitions). Included only by grammar.cpp.
//
// Every declaration starts with its keyword, so the language needs no
// separators and newlines are plain whitespace. After a construct's first
// token the rest is expected (`>`): a mismatch there is an error at that
// point, named by the rule or literal that was expected.
#pragma once

#include <string>

#include "compiler/ast/ast_adapted.hpp"
#include "compiler/ast/keywords.hpp"
#include "compiler/parse/grammar.hpp"
#include "compiler/parse/handlers.hpp"

namespace taylorc::parse::grammar {

using x3::attr;
using x3::lexeme;
using x3::lit;
namespace ascii = x3::ascii;

// --- lexical -----------------------------------------------------------------

// Whitespace and '#' comments. The comment body may hold any byte (UTF-8).
auto const skipper = ascii::space | (lit('#') >> *(x3::standard::char_ - x3::eol));

auto const ident_char = ascii::alnum | ascii::char_('_');

// A keyword is a whole word: `model` but not the prefix of `models`.
template <typename Parser>
auto whole_word(const Parser& p) {
  return lexeme[p >> !ident_char];
}
inline auto kw(const char* keyword) { return whole_word(lit(keyword)); }

// Words that structure declarations; they can never start an operand, so that
// `der x = <newline> der y = ...` reports the missing expression at the `der`.
struct reserved_symbols : x3::symbols<int> {
  reserved_symbols() {
    for (std::string_view w : ast::kStructuralKeywords) add(std::string(w), 0);
  }
};
struct def_kind_symbols : x3::symbols<ast::DefKind> {
  def_kind_symbols() {
    add("const", ast::DefKind::Const)("state", ast::DefKind::State)("let", ast::DefKind::Let)("der", ast::DefKind::Der)(
        "output", ast::DefKind::Output)("mode", ast::DefKind::Mode);
  }
};
struct direction_symbols : x3::symbols<ast::Direction> {
  direction_symbols() { add("up", ast::Direction::Up)("down", ast::Direction::Down)("any", ast::Direction::Any); }
};
struct finder_symbols : x3::symbols<ast::Finder> {
  finder_symbols() {
    add("poly", ast::Finder::Poly)("ratio", ast::Finder::Ratio)("muller", ast::Finder::Muller)("newton",
                                                                                               ast::Finder::Newton);
  }
};
const reserved_symbols reserved;
const def_kind_symbols def_kinds;
const direction_symbols directions;
const finder_symbols finders;

// --- rule ids ----------------------------------------------------------------

struct module_class : report_errors {};
struct word_class {};
struct name_class : annotate {};
struct number_text_class {};
struct number_class : annotate {};
struct expr_class : annotate {};
struct add_op_class : annotate {};
struct product_class : annotate {};
struct mul_op_class : annotate {};
struct power_class : annotate {};
struct pow_op_class : annotate {};
struct factor_class : annotate {};
struct operand_class {};
struct paren_class {};
struct call_class : annotate {};
struct index_class : annotate {};
struct piecewise_class : annotate {};
struct branches_class {};
struct branch_class : annotate {};
struct otherwise_class {};
struct declaration_class {};
struct model_decl_class : annotate {};
struct import_decl_class : annotate {};
struct file_name_class {};
struct definition_class : annotate {};
struct param_decl_class : annotate {};
struct array_size_class {};
struct param_value_class {};
struct array_literal_class : annotate {};
struct table_decl_class : annotate {};
struct event_decl_class : annotate {};
struct arrow_class {};
struct arrow_token_class {};
struct actions_class {};
struct action_class : annotate {};
struct action_keyword_class : annotate {};
struct finder_class {};
struct end_of_input_class {};
struct operator_class {};
struct close_args_class {};
struct close_list_class {};
struct expr_list_class {};

// --- rules -------------------------------------------------------------------
// The string is what an error says is expected when the rule fails.

x3::rule<word_class, std::string> const word = "a name";
x3::rule<name_class, ast::Name> const name = "a name";
x3::rule<number_text_class, std::string> const number_text = "a number";
x3::rule<number_class, ast::Number> const number = "a number";

x3::rule<expr_class, ast::Expr> const expr = "an expression";
x3::rule<add_op_class, ast::AddOp> const add_op = "an expression";
x3::rule<product_class, ast::Product> const product = "an expression";
x3::rule<mul_op_class, ast::MulOp> const mul_op = "an expression";
x3::rule<power_class, ast::Power> const power = "an expression";
x3::rule<pow_op_class, ast::PowOp> const pow_op = "an expression";
x3::rule<factor_class, ast::Factor> const factor = "an expression";
x3::rule<operand_class, ast::Operand> const operand = "an expression";
x3::rule<paren_class, ast::Expr> const paren = "an expression";
x3::rule<expr_list_class, std::vector<ast::Expr>> const expr_list = "an expression";
x3::rule<call_class, ast::Call> const call = "a call";
x3::rule<close_args_class> const close_args = "',' or ')'";
x3::rule<index_class, ast::Index> const index = "an indexed name";
x3::rule<piecewise_class, ast::Piecewise> const piecewise = "'piecewise'";
x3::rule<branches_class, std::vector<ast::Branch>> const branches = "a branch '< bound : value'";
x3::rule<branch_class, ast::Branch> const branch = "a branch '< bound : value'";
x3::rule<otherwise_class, ast::Expr> const otherwise = "'<' or 'else'";

module_type const top = "a module";
x3::rule<end_of_input_class> const end_of_input = kExpectDeclaration;
x3::rule<operator_class> const missing_operator = kExpectOperator;
x3::rule<declaration_class, ast::Declaration> const declaration = "a declaration";
x3::rule<model_decl_class, ast::ModelDecl> const model_decl = "'model'";
x3::rule<import_decl_class, ast::ImportDecl> const import_decl = "'import'";
x3::rule<file_name_class, std::string> const file_name = "a file name in quotes";
x3::rule<definition_class, ast::Definition> const definition = "a definition";
x3::rule<param_decl_class, ast::ParamDecl> const param_decl = "'param'";
x3::rule<array_size_class, unsigned> const array_size = "an array size";
x3::rule<param_value_class, x3::variant<ast::Expr, ast::ArrayLiteral>> const param_value = "a default value";
x3::rule<array_literal_class, ast::ArrayLiteral> const array_literal = "'['";
x3::rule<close_list_class> const close_list = "',' or ']'";
x3::rule<table_decl_class, ast::TableDecl> const table_decl = "'table'";
x3::rule<event_decl_class, ast::EventDecl> const event_decl = "'event'";
x3::rule<arrow_class, ast::Direction> const arrow = "'up', 'down', 'any' or '->'";
x3::rule<arrow_token_class> const arrow_token = "'->'";
x3::rule<actions_class, std::vector<ast::Action>> const actions = "an action ('stop', 'record' or NAME = expression)";
x3::rule<action_class, ast::Action> const action = "an action ('stop', 'record' or NAME = expression)";
x3::rule<action_keyword_class, ast::Name> const action_keyword = "'stop' or 'record'";
x3::rule<finder_class, ast::Finder> const finder = "a root finder ('poly', 'ratio', 'muller' or 'newton')";

// --- expressions -------------------------------------------------------------
// Precedence is in the shape, loosest first: expr (+ -), product (* /), power
// (^ chains of factors). A factor's prefix signs are kept with it; the
// checker applies them to the rest of the chain, so they bind looser than ^.

auto const word_def = lexeme[(ascii::alpha | ascii::char_('_')) >> *ident_char];
// A name, read or declared: never a keyword.
auto const name_def = !whole_word(reserved) >> word;
// Kept as written; the checker converts it (and reports out-of-range values).
auto const digits = +ascii::digit;
auto const number_text_def = x3::raw[lexeme[(digits >> -('.' >> *ascii::digit) | '.' >> digits) >>
                                            -(ascii::char_("eE") >> -ascii::char_("+-") >> digits)]];
auto const number_def = number_text;

auto const expr_def = product >> *add_op;
// '-' but not the start of an event's '->'.
auto const minus = ascii::char_('-') >> !lit('>');
auto const add_op_def = (ascii::char_('+') | minus) > product;
auto const product_def = power >> *mul_op;
auto const mul_op_def = (ascii::char_('*') | ascii::char_('/')) > power;
auto const power_def = factor >> *pow_op;
auto const pow_op_def = ascii::char_('^') > factor;
auto const sign = minus | ascii::char_('+');
auto const factor_def = (+sign > operand) | (attr(std::string()) >> operand);
auto const operand_def = number | piecewise | call | index | name | paren;
auto const paren_def = '(' > expr > ')';
auto const expr_list_def = expr >> *(',' > expr);
auto const call_def = (name >> '(') > -expr_list > close_args;
auto const close_args_def = lit(')');
auto const index_def = (name >> '[') > expr > ']';

auto const piecewise_def = kw("piecewise") > '(' > expr > ')' > '{' > branches > otherwise > '}';
auto const branches_def = +branch;
auto const branch_def = '<' > expr > ':' > expr;
auto const otherwise_def = kw("else") > ':' > expr;

// --- declarations ------------------------------------------------------------

auto const top_def = x3::skip(skipper)[*declaration > end_of_input];
// After the last complete declaration: the end, or an operand that lacks an
// operator before it (reported as such by the handler when on the same line).
auto const end_of_input_def = x3::eoi | (&(number_text | name | '(') > missing_operator);
auto const missing_operator_def = !x3::eps;
auto const declaration_def = model_decl | import_decl | definition | param_decl | table_decl | event_decl;

auto const model_decl_def = kw("model") > name;
auto const import_decl_def = kw("import") > file_name;
auto const file_name_def = lexeme['"' > *(x3::standard::char_ - '"' - x3::eol) > '"'];
auto const definition_def = whole_word(def_kinds) > name > '=' > expr;

auto const param_decl_def = kw("param") > name > -('[' > array_size > ']') > '=' > param_value;
auto const array_size_def = x3::uint_;
auto const param_value_def = array_literal | expr;
auto const array_literal_def = '[' > expr_list > close_list;
auto const close_list_def = lit(']');

auto const table_decl_def = kw("table") > name > '(' > name > ')';

auto const event_decl_def = kw("event") > name > ':' > expr > arrow > actions > -(kw("using") > finder);
auto const arrow_def = (whole_word(directions) > arrow_token) | (attr(ast::Direction::Any) >> arrow_token);
auto const arrow_token_def = lit("->");
auto const actions_def = action > *(',' > action);
auto const action_def = (action_keyword >> attr(boost::optional<ast::Expr>())) | (name > '=' > expr);
auto const action_keyword_def = whole_word(x3::string("stop") | x3::string("record"));
auto const finder_def = whole_word(finders);

BOOST_SPIRIT_DEFINE(word, name, number_text, number, expr, add_op, product, mul_op, power, pow_op, factor, operand,
                    paren, expr_list, call, close_args, index, piecewise, branches, branch, otherwise)
BOOST_SPIRIT_DEFINE(top, end_of_input, missing_operator, declaration, model_decl, import_decl, file_name, definition,
                    param_decl, array_size, param_value, array_literal, close_list, table_decl, event_decl, arrow,
                    arrow_token, actions, action, action_keyword, finder)

}  // namespace taylorc::parse::grammar

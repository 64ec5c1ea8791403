// The syntax tree of one .ode file, exactly as written: names unresolved,
// operator chains flat (precedence is in the shape, associativity is applied
// by the checker), nothing folded.
//
// Every node that an error can point at is x3::position_tagged. The parser
// stores byte offsets into the source text directly in id_first/id_last (the
// text itself is the position cache), see parse/annotate.hpp.
#pragma once

#include <string>
#include <vector>

#include <boost/optional.hpp>
#include <boost/spirit/home/x3/support/ast/position_tagged.hpp>
#include <boost/spirit/home/x3/support/ast/variant.hpp>

namespace taylorc::ast {

namespace x3 = boost::spirit::x3;

// Byte offset of the first character of a node.
inline std::size_t offset_of(const x3::position_tagged& node) {
  return node.id_first < 0 ? 0 : static_cast<std::size_t>(node.id_first);
}

struct Name : x3::position_tagged {
  std::string text;
};

// A numeric literal as written ("1", ".5", "2.5E+10"): unsigned, the sign is
// an operator. The checker converts it, so range errors point at it.
struct Number : x3::position_tagged {
  std::string text;
};

struct Call;
struct Index;
struct Piecewise;
struct Expr;

// An operand of the operator chains: a leaf or a bracketed construct.
// Parenthesised expressions are the Expr alternative.
struct Operand : x3::variant<Number, Name, x3::forward_ast<Call>, x3::forward_ast<Index>, x3::forward_ast<Piecewise>,
                             x3::forward_ast<Expr>> {
  using base_type::base_type;
  using base_type::operator=;
};

// Prefix signs and an operand: "- -x" is {"--", x}.
struct Factor : x3::position_tagged {
  std::string signs;
  Operand operand;
};

// Binary operators: `op` and the right operand; tagged at the operator.
struct PowOp : x3::position_tagged {
  char op = '^';
  Factor operand;
};

// f0 ^ f1 ^ ... ^ fn, right-associative; each factor's signs apply to the
// whole rest of the chain: -x^2 is -(x^2) and x^-y^2 is x^(-(y^2)).
struct Power : x3::position_tagged {
  Factor first;
  std::vector<PowOp> rest;
};

struct MulOp : x3::position_tagged {
  char op = '*';
  Power operand;
};

struct Product : x3::position_tagged {
  Power first;
  std::vector<MulOp> rest;
};

struct AddOp : x3::position_tagged {
  char op = '+';
  Product operand;
};

struct Expr : x3::position_tagged {
  Product first;
  std::vector<AddOp> rest;
};

// NAME(args...): a built-in function or a table.
struct Call : x3::position_tagged {
  Name function;
  std::vector<Expr> args;
};

// NAME[index]: an element of an array parameter.
struct Index : x3::position_tagged {
  Name array;
  Expr index;
};

// "< bound : value"
struct Branch : x3::position_tagged {
  Expr bound;
  Expr value;
};

struct Piecewise : x3::position_tagged {
  Expr argument;
  std::vector<Branch> branches;
  Expr otherwise;
};

// --- declarations ----------------------------------------------------------

struct ModelDecl : x3::position_tagged {
  Name name;
};

struct ImportDecl : x3::position_tagged {
  std::string path;
};

// const, state, let, der, output and mode share the shape KEYWORD NAME = expr.
enum class DefKind { Const, State, Let, Der, Output, Mode };

struct Definition : x3::position_tagged {
  DefKind kind = DefKind::Const;
  Name name;
  Expr value;
};

struct ArrayLiteral : x3::position_tagged {
  std::vector<Expr> elements;
};

struct ParamDecl : x3::position_tagged {
  Name name;
  boost::optional<unsigned> size;  // param w[3]
  x3::variant<Expr, ArrayLiteral> value;
};

struct TableDecl : x3::position_tagged {
  Name name;
  Name argument;  // documentation only
};

enum class Direction { Any, Up, Down };
enum class Finder { Poly, Ratio, Muller, Newton };

// `stop`, `record` (target only) or `target = value`.
struct Action : x3::position_tagged {
  Name target;
  boost::optional<Expr> value;
};

struct EventDecl : x3::position_tagged {
  Name name;
  Expr function;
  Direction direction = Direction::Any;  // Any when not written
  std::vector<Action> actions;
  boost::optional<Finder> finder;
};

struct Declaration : x3::variant<ModelDecl, ImportDecl, Definition, ParamDecl, TableDecl, EventDecl> {
  using base_type::base_type;
  using base_type::operator=;
};

struct Module {
  std::vector<Declaration> declarations;
};

}  // namespace taylorc::ast

// The grammar: what it accepts and the syntax tree it builds.
#include <gtest/gtest.h>

#include "compiler/parse/parser.hpp"

namespace taylorc {
namespace {

namespace x3 = boost::spirit::x3;

ast::Module parse_text(const std::string& text) { return parse::parse(std::make_shared<SourceFile>("t.ode", text)); }

template <typename T>
const T& decl(const ast::Module& m, std::size_t i) {
  return boost::get<T>(m.declarations.at(i).get());
}

// The single operand of an expression without operators.
const ast::Operand& sole_operand(const ast::Expr& e) {
  EXPECT_TRUE(e.rest.empty() && e.first.rest.empty() && e.first.first.rest.empty());
  return e.first.first.first.operand;
}

TEST(Parse, DeclarationKinds) {
  const auto m = parse_text(
      "model m import \"x.ode\" const a = 1 param p = 2 param w[2] = [1, 2] state x = 0 "
      "let l = x der x = l output o = x mode q = 1 table tb(s) event e: x -> stop");
  ASSERT_EQ(m.declarations.size(), 12u);
  EXPECT_EQ(decl<ast::ModelDecl>(m, 0).name.text, "m");
  EXPECT_EQ(decl<ast::ImportDecl>(m, 1).path, "x.ode");
  const ast::DefKind kinds[] = {ast::DefKind::Const, ast::DefKind::State,  ast::DefKind::Let,
                                ast::DefKind::Der,   ast::DefKind::Output, ast::DefKind::Mode};
  const std::size_t at[] = {2, 5, 6, 7, 8, 9};
  for (int i = 0; i < 6; ++i) EXPECT_EQ(decl<ast::Definition>(m, at[i]).kind, kinds[i]);
  EXPECT_FALSE(decl<ast::ParamDecl>(m, 3).size);
  EXPECT_EQ(*decl<ast::ParamDecl>(m, 4).size, 2u);
  EXPECT_EQ(decl<ast::TableDecl>(m, 10).argument.text, "s");
  EXPECT_EQ(decl<ast::EventDecl>(m, 11).name.text, "e");
}

TEST(Parse, NumbersAreKeptAsWritten) {
  for (const char* n : {"1", "1.5", ".5", "1e-3", "2.5E+10", "3."}) {
    const auto m = parse_text(std::string("const a = ") + n);
    const auto& op = sole_operand(decl<ast::Definition>(m, 0).value);
    EXPECT_EQ(boost::get<ast::Number>(op).text, n);
  }
}

TEST(Parse, NamesThatStartLikeKeywordsOrInfinity) {
  const auto m = parse_text("let models = info + nan_count + statex + t0");
  EXPECT_EQ(decl<ast::Definition>(m, 0).name.text, "models");
  EXPECT_EQ(decl<ast::Definition>(m, 0).value.rest.size(), 3u);
}

TEST(Parse, NodesCarryByteOffsets) {
  const auto m = parse_text("model m\nder x = a + b");
  const auto& d = decl<ast::Definition>(m, 1);
  EXPECT_EQ(d.id_first, 8);                 // at 'der'
  EXPECT_EQ(d.name.id_first, 12);           // at 'x'
  EXPECT_EQ(d.value.id_first, 16);          // at 'a'
  EXPECT_EQ(d.value.rest[0].id_first, 18);  // at '+'
  EXPECT_EQ(d.value.id_last, 21);
}

TEST(Parse, PowerChainsAndSignsAreFlat) {
  const auto m = parse_text("let a = -x^-y^2");
  const auto& power = decl<ast::Definition>(m, 0).value.first.first;
  EXPECT_EQ(power.first.signs, "-");
  ASSERT_EQ(power.rest.size(), 2u);
  EXPECT_EQ(power.rest[0].operand.signs, "-");
  EXPECT_EQ(power.rest[1].operand.signs, "");
}

TEST(Parse, PiecewiseBranchesNeedNoNewlines) {
  const auto m = parse_text("let k = piecewise(h) { < 1 : 2 < 3 : 4 else : 5 }");
  const auto& op = sole_operand(decl<ast::Definition>(m, 0).value);
  const auto& pw = boost::get<x3::forward_ast<ast::Piecewise>>(op).get();
  EXPECT_EQ(pw.branches.size(), 2u);
}

TEST(Parse, EventParts) {
  const auto m = parse_text("event e: h-1 up -> v = -v, record, stop using muller");
  const auto& e = decl<ast::EventDecl>(m, 0);
  EXPECT_EQ(e.direction, ast::Direction::Up);
  ASSERT_EQ(e.actions.size(), 3u);
  EXPECT_TRUE(e.actions[0].value);
  EXPECT_EQ(e.actions[1].target.text, "record");
  EXPECT_FALSE(e.actions[1].value);
  EXPECT_EQ(e.actions[2].target.text, "stop");
  EXPECT_EQ(*e.finder, ast::Finder::Muller);
}

TEST(Parse, ArrowDirectlyAfterTheFunction) {
  const auto m = parse_text("event e: x->stop");
  EXPECT_EQ(decl<ast::EventDecl>(m, 0).direction, ast::Direction::Any);
  EXPECT_EQ(decl<ast::EventDecl>(m, 0).function.rest.size(), 0u);
}

TEST(Parse, CommentsAndWhitespaceAnywhere) {
  const auto m = parse_text("# head\nmodel m # after\n\n\tder x = (a # inside\n + b)\r\n# tail with \xc3\xa9 utf-8");
  EXPECT_EQ(m.declarations.size(), 2u);
}

TEST(Parse, EmptyInputIsAnEmptyModule) {
  EXPECT_TRUE(parse_text("").declarations.empty());
  EXPECT_TRUE(parse_text("  # only a comment\n").declarations.empty());
}

TEST(Parse, SyntaxErrorsSayWhatWasExpected) {
  const auto message = [](const std::string& text) {
    try {
      parse_text(text);
    } catch (const CompileError& e) {
      const std::string m = e.what();
      return m.substr(0, m.find('\n'));
    }
    return std::string("no error");
  };
  EXPECT_EQ(message("der x = (1"), "t.ode:1:11: error: expecting ')'");
  EXPECT_EQ(message("der x = 1 +"), "t.ode:1:12: error: expecting an expression");
  EXPECT_EQ(message("state 1 = 2"), "t.ode:1:7: error: expecting a name");
  EXPECT_EQ(message("state der = 2"), "t.ode:1:7: error: expecting a name");
  EXPECT_EQ(message("param w[x] = 1"), "t.ode:1:9: error: expecting an array size");
  EXPECT_EQ(message("param w[2] = [1 2]"), "t.ode:1:17: error: expecting ',' or ']'");
  EXPECT_EQ(message("table f x"), "t.ode:1:9: error: expecting '('");
  EXPECT_EQ(message("event e x -> stop"), "t.ode:1:9: error: expecting ':'");
  EXPECT_EQ(message("event e: x sideways -> stop"), "t.ode:1:12: error: expecting 'up', 'down', 'any' or '->'");
  EXPECT_EQ(message("let k = piecewise(h) { < 1 : 2 }"), "t.ode:1:32: error: expecting '<' or 'else'");
  EXPECT_EQ(message("der x = y $"),
            "t.ode:1:11: error: expecting " + std::string("a declaration ('model', 'import', 'const', "
                                                          "'param', 'state', 'let', 'der', 'output', 'mode', "
                                                          "'table' or 'event')"));
}

}  // namespace
}  // namespace taylorc

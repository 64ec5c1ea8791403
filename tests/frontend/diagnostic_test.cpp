// format_diagnostic and SourceFile: the one format of every error.
#include <gtest/gtest.h>

#include "compiler/source/diagnostic.hpp"

namespace taylorc {
namespace {

SourceLoc at(const SourceFilePtr& file, std::size_t offset) { return SourceLoc{file, offset}; }

TEST(SourceFile, LineAndColumn) {
  auto f = std::make_shared<SourceFile>("f.ode", "ab\ncd\n\nx");
  EXPECT_EQ(f->line_col(0).line, 1);
  EXPECT_EQ(f->line_col(0).col, 1);
  EXPECT_EQ(f->line_col(2).col, 3);  // the newline itself
  EXPECT_EQ(f->line_col(3).line, 2);
  EXPECT_EQ(f->line_col(6).line, 3);
  EXPECT_EQ(f->line_col(7).line, 4);
  EXPECT_EQ(f->line_col(999).line, 4);  // clamped to the end
  EXPECT_EQ(f->line_text(2), "cd");
  EXPECT_EQ(f->line_text(3), "");
  EXPECT_EQ(f->line_text(4), "x");
  EXPECT_EQ(f->line_text(5), "");
}

TEST(SourceFile, CrlfLinesLoseTheirCarriageReturn) {
  auto f = std::make_shared<SourceFile>("f.ode", "ab\r\ncd\r\n");
  EXPECT_EQ(f->line_text(1), "ab");
  EXPECT_EQ(f->line_col(4).line, 2);
}

TEST(Diagnostic, ExactFormat) {
  auto f = std::make_shared<SourceFile>("path/to/file.ode", std::string(11, '\n') + "der x = foo + 1\n");
  EXPECT_EQ(format_diagnostic(at(f, 11 + 8), "unknown name 'foo'"),
            "path/to/file.ode:12:9: error: unknown name 'foo'\n"
            "   12 | der x = foo + 1\n"
            "      |         ^");
}

TEST(Diagnostic, TabsAreKeptInTheCaretLine) {
  auto f = std::make_shared<SourceFile>("f.ode", "\tder x =\tfoo\n");
  EXPECT_EQ(format_diagnostic(at(f, 9), "m"),
            "f.ode:1:10: error: m\n"
            "    1 | \tder x =\tfoo\n"
            "      | \t       \t^");
}

TEST(Diagnostic, WideLineNumbersWidenTheGutter) {
  auto f = std::make_shared<SourceFile>("f.ode", std::string(123456, '\n') + "x\n");
  EXPECT_EQ(format_diagnostic(at(f, 123456), "m"),
            "f.ode:123457:1: error: m\n"
            "123457 | x\n"
            "       | ^");
}

TEST(Diagnostic, MultiByteCharactersTakeOneColumn) {
  auto f = std::make_shared<SourceFile>("f.ode", "let \xc3\xa9t\xc3\xa9 = x\n");
  // col counts bytes; the caret counts characters.
  EXPECT_EQ(format_diagnostic(at(f, 11), "m"),
            "f.ode:1:12: error: m\n"
            "    1 | let \xc3\xa9t\xc3\xa9 = x\n"
            "      |          ^");
}

TEST(Diagnostic, ControlBytesAreShownAsQuestionMarks) {
  auto f = std::make_shared<SourceFile>("f.ode", std::string("a\0b", 3));
  EXPECT_EQ(format_diagnostic(at(f, 1), "m"),
            "f.ode:1:2: error: m\n"
            "    1 | a?b\n"
            "      |  ^");
}

TEST(Diagnostic, LongLinesAreCutAroundTheCaret) {
  auto f = std::make_shared<SourceFile>("f.ode", std::string(300, 'a') + "X" + std::string(300, 'b'));
  const std::string d = format_diagnostic(at(f, 300), "m");
  const auto quoted = d.substr(d.find('\n') + 1, d.rfind('\n') - d.find('\n') - 1);
  const auto caret = d.substr(d.rfind('\n') + 1);
  EXPECT_LT(quoted.size(), 120u);
  EXPECT_EQ(quoted.substr(0, 11), "    1 | ...");
  EXPECT_EQ(quoted.substr(quoted.size() - 3), "...");
  EXPECT_EQ(quoted[caret.size() - 1], 'X');  // the caret is under the X
}

TEST(Diagnostic, OffsetAtTheEndOfTheFile) {
  auto f = std::make_shared<SourceFile>("f.ode", "der x =");
  EXPECT_EQ(format_diagnostic(at(f, 7), "expecting an expression"),
            "f.ode:1:8: error: expecting an expression\n"
            "    1 | der x =\n"
            "      |        ^");
}

TEST(Diagnostic, WithoutAFile) {
  EXPECT_EQ(format_diagnostic(SourceLoc{}, "cannot open 'x.ode'"), "error: cannot open 'x.ode'");
}

TEST(CompileError, CarriesTheFormattedMessage) {
  auto f = std::make_shared<SourceFile>("f.ode", "x");
  const CompileError e(at(f, 0), "m");
  EXPECT_EQ(std::string(e.what()), format_diagnostic(at(f, 0), "m"));
}

}  // namespace
}  // namespace taylorc

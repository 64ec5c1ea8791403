// No input crashes, hangs or throws anything but a CompileError.
#include <gtest/gtest.h>

#include <random>

#include "compiler/check/load.hpp"

namespace taylorc {
namespace {

// Loads `text`; returns "" on success, else the first line of the error.
// Any exception other than CompileError fails the test.
std::string outcome(const std::string& text) {
  try {
    load_model_string(text, "t.ode");
    return "";
  } catch (const CompileError& e) {
    const std::string m = e.what();
    return m.substr(0, m.find('\n'));
  }
}

std::string repeat(const std::string& s, int n) {
  std::string out;
  for (int i = 0; i < n; ++i) out += s;
  return out;
}

const std::string kHead = "model m\nstate x = 1\n";

TEST(Robustness, DeeplyNestedParentheses) {
  const std::string text = kHead + "der x = " + repeat("(", 10000) + "x" + repeat(")", 10000);
  EXPECT_EQ(outcome(text), "t.ode:3:265: error: brackets nested too deeply (the limit is 256 levels)");
}

TEST(Robustness, DeeplyNestedCallsAndPiecewise) {
  EXPECT_NE(outcome(kHead + "der x = " + repeat("sin(", 5000) + "x" + repeat(")", 5000)), "");
  EXPECT_NE(outcome(kHead + "der x = " + repeat("piecewise(x) { < 0 : 1 else : ", 5000) + "x" + repeat("}", 5000)), "");
}

TEST(Robustness, NestingUpToTheLimitIsAccepted) {
  EXPECT_EQ(outcome(kHead + "der x = " + repeat("(", 256) + "x" + repeat(")", 256)), "");
  EXPECT_EQ(outcome(kHead + "der x = " + repeat("sin(", 256) + "x" + repeat(")", 256)), "");
}

TEST(Robustness, LongOperatorChains) {
  // Flat in the syntax tree; the built tree is as deep as the chain.
  EXPECT_EQ(outcome(kHead + "der x = x" + repeat(" + x", 4000)), "");
  EXPECT_EQ(outcome(kHead + "der x = x" + repeat(" + x", 6000)).substr(0, 42),
            "t.ode:3:20007: error: expression is too de");
  EXPECT_EQ(outcome(kHead + "der x = 1" + repeat(" + 1", 100000) + " + x"), "");  // folds
  EXPECT_EQ(outcome(kHead + "der x = " + repeat("- ", 100001) + "x"), "");
  EXPECT_EQ(outcome(kHead + "der x = x" + repeat("^1", 100000)), "");
}

TEST(Robustness, DeepTreesThroughLets) {
  // Each let doubles nothing but adds one level: depth grows past the limit.
  std::string body = kHead + "let l0 = x\n";
  for (int i = 1; i <= 6000; ++i) body += "let l" + std::to_string(i) + " = l" + std::to_string(i - 1) + " + x\n";
  body += "der x = l6000";
  EXPECT_NE(outcome(body).find("expression is too deep"), std::string::npos);
}

TEST(Robustness, ExponentialTreesStayShared) {
  // 2^60 nodes as a tree, 60 as a DAG: must check in no time.
  std::string body = kHead + "let l0 = x\n";
  for (int i = 1; i <= 60; ++i)
    body += "let l" + std::to_string(i) + " = l" + std::to_string(i - 1) + " * l" + std::to_string(i - 1) + "\n";
  body += "der x = l60";
  EXPECT_EQ(outcome(body), "");
}

TEST(Robustness, BinaryGarbage) {
  std::mt19937 rng(42);
  for (int round = 0; round < 200; ++round) {
    std::string text(1 + rng() % 200, '\0');
    for (auto& c : text) c = static_cast<char>(rng());
    EXPECT_NE(outcome(text), "");
  }
  EXPECT_EQ(outcome(std::string("model m\0", 8)), "t.ode:1:8: error: file is not text (byte 0x00 at offset 7)");
  EXPECT_EQ(outcome("model m # caf\xe9\n"), "t.ode:1:14: error: file is not text (byte 0xe9 at offset 13)");
}

const std::string kBall = R"(model ball
param g = 9.81
param w[2] = [1, 2]
state h = 10
state v = 0
mode phase = 0
table wind(h)
let k = piecewise(h) { < 2.0 : 0.1 < 5.0 : 0.1 + 0.01 * (h - 2.0) else : 0.13 }
der h = v
der v = -g - k * v + wind(h) * w[1] + sin(t)^2
output e = v^2 / 2 + g * h
event bounce: h down -> v = -0.9 * v, phase = phase + 1
event timeout: t - 30 up -> stop using poly
)";

TEST(Robustness, EveryPrefixOfAModel) {
  ASSERT_EQ(outcome(kBall), "");
  for (std::size_t n = 0; n < kBall.size(); ++n) outcome(kBall.substr(0, n));
}

TEST(Robustness, RandomEdits) {
  std::mt19937 rng(7);
  const std::string alphabet = "()[]{}<>:,=+-*/^#.\"\n\t 0123456789eExyzhvtgkw_";
  for (int round = 0; round < 3000; ++round) {
    std::string text = kBall;
    for (int edits = 1 + rng() % 4; edits > 0; --edits) {
      const std::size_t at = rng() % text.size();
      switch (rng() % 3) {
        case 0: text[at] = alphabet[rng() % alphabet.size()]; break;
        case 1: text.erase(at, 1 + rng() % 8); break;
        default: text.insert(at, 1, alphabet[rng() % alphabet.size()]); break;
      }
      if (text.empty()) text.push_back('x');
    }
    outcome(text);  // anything but a crash or a foreign exception
  }
}

}  // namespace
}  // namespace taylorc

// Random well-formed models for the differential fuzzer and its regression
// test: every choice (expression shape, operator, function, constant,
// initial value, order, time) is read from a byte string, so a fuzzer's
// mutations explore models and a fixed seed reproduces one. The models use
// every expression form of the language that a right-hand side may hold
// (arithmetic, powers, all built-in functions, piecewise, t, params).
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

namespace taylorc::fuzzing {

// Choices from bytes; zeros once exhausted (which ends recursion: leaf).
class ByteSource {
 public:
  ByteSource(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  unsigned next() { return pos_ < size_ ? data_[pos_++] : 0u; }
  unsigned pick(unsigned n) { return next() % n; }
  // A moderate number written exactly as text (%.17g round-trips).
  std::string number() {
    static const char* const kNice[] = {"0.5", "1", "2", "3", "0.1", "1e-3", "7.25", "pi", "0.75", "10"};
    const unsigned b = next();
    if (b < 160) return kNice[b % 10];
    const double v = static_cast<double>(static_cast<int>(next() << 8 | next()) - 32768) / 4096.0;
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.17g", v < 0 ? -v : v);  // unsigned: '-' is the operator
    return buf;
  }

 private:
  const std::uint8_t* data_;
  std::size_t size_, pos_ = 0;
};

struct GeneratedModel {
  std::string text;  // the .ode source
  int order = 0;     // the Taylor order to compare at
  double t = 0.0;    // the expansion time
};

inline std::string expression(ByteSource& in, int depth) {
  static const char* const kLeaves[] = {"x", "y", "z", "p", "t"};
  static const char* const kFunctions[] = {"sqrt", "exp",  "log",  "sin",  "cos",  "tan",
                                           "asin", "acos", "atan", "sinh", "cosh", "tanh"};
  static const char* const kExponents[] = {"2", "3", "0.5", "-1", "1.5", "-2", "4", "-0.5", "1", "0"};
  const unsigned kind = depth <= 0 ? in.pick(2) : in.pick(10);
  switch (kind) {
    case 0: return kLeaves[in.pick(5)];
    case 1: return in.number();
    case 2:
    case 3: {
      static const char* const kOps[] = {" + ", " - ", " * ", " / "};
      const std::string a = expression(in, depth - 1);
      return "(" + a + kOps[in.pick(4)] + expression(in, depth - 1) + ")";
    }
    case 4: return "(-" + expression(in, depth - 1) + ")";
    case 5: {  // appended, not "(" + s + ...: GCC 12's -Wstringop-overflow false positive
      std::string e = "(";
      e.append(expression(in, depth - 1)).append(")^(").append(kExponents[in.pick(10)]).append(")");
      return e;
    }
    case 6:
    case 7: {
      const char* f = kFunctions[in.pick(12)];
      return std::string(f) + "(" + expression(in, depth - 1) + ")";
    }
    case 8: {
      const std::string a = expression(in, depth - 1);
      return "atan2(" + a + ", " + expression(in, depth - 1) + ")";
    }
    default: {  // two or three branches at increasing breakpoints
      const std::string arg = expression(in, depth - 1);
      const double b1 = static_cast<double>(in.pick(41)) / 8.0 - 2.5;
      const double b2 = b1 + 0.125 + static_cast<double>(in.pick(16)) / 8.0;
      char bp[80];
      std::string s = "piecewise(" + arg + ") { < ";
      std::snprintf(bp, sizeof bp, "%.17g", b1);
      s += std::string(b1 < 0 ? "(" : "") + bp + (b1 < 0 ? ")" : "") + " : " + expression(in, depth - 1);
      if (in.pick(2)) {
        std::snprintf(bp, sizeof bp, "%.17g", b2);
        s += std::string(" < ") + (b2 < 0 ? "(" : "") + bp + (b2 < 0 ? ")" : "") + " : " + expression(in, depth - 1);
      }
      return s + " else : " + expression(in, depth - 1) + " }";
    }
  }
}

inline GeneratedModel generate_model(const std::uint8_t* data, std::size_t size) {
  ByteSource in(data, size);
  GeneratedModel g;
  g.order = 1 + static_cast<int>(in.pick(16));  // the unrolled shape needs an order >= 1
  g.t = static_cast<double>(in.pick(64)) / 16.0 - 2.0;
  const int depth = 1 + static_cast<int>(in.pick(5));
  std::string s = "model fuzz\nparam p = " + in.number() + "\n";
  for (const char* v : {"x", "y", "z"})
    s += std::string("state ") + v + " = " + (in.pick(2) ? "-" : "") + in.number() + "\n";
  for (const char* v : {"x", "y", "z"}) s += std::string("der ") + v + " = " + expression(in, depth) + "\n";
  s += "output o = " + expression(in, depth) + "\n";
  g.text = s;
  return g;
}

}  // namespace taylorc::fuzzing

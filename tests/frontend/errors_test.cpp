// Golden diagnostics: every errors/NN_name.ode must fail to load with exactly
// the message in errors/NN_name.expected.
//
// Paths in messages are made relative to the errors directory, so the
// expected files do not depend on where the tree is checked out. Set
// TAYLORC_UPDATE_GOLDEN=1 to rewrite the expected files from the output.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "compiler/check/load.hpp"

namespace taylorc {
namespace {

namespace fs = std::filesystem;

const fs::path kErrorsDir = TAYLORC_FRONTEND_ERRORS_DIR;

std::vector<std::string> error_cases() {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(kErrorsDir))
    if (entry.is_regular_file() && entry.path().extension() == ".ode") names.push_back(entry.path().stem().string());
  std::sort(names.begin(), names.end());
  return names;
}

std::string read(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string relative_paths(std::string message) {
  const std::string prefix = kErrorsDir.string() + "/";
  for (std::size_t at; (at = message.find(prefix)) != std::string::npos;) message.erase(at, prefix.size());
  return message;
}

class GoldenError : public testing::TestWithParam<std::string> {};

TEST_P(GoldenError, MessageMatches) {
  const fs::path input = kErrorsDir / (GetParam() + ".ode");
  const fs::path expected_path = kErrorsDir / (GetParam() + ".expected");
  std::string message;
  try {
    load_model_file(input.string());
    FAIL() << input << " loaded without error";
  } catch (const CompileError& e) {
    message = relative_paths(e.what());
  }
  if (std::getenv("TAYLORC_UPDATE_GOLDEN")) {
    std::ofstream(expected_path, std::ios::binary) << message << "\n";
    return;
  }
  std::string expected = read(expected_path);
  ASSERT_FALSE(expected.empty()) << "missing " << expected_path;
  while (!expected.empty() && expected.back() == '\n') expected.pop_back();
  EXPECT_EQ(message, expected);
}

INSTANTIATE_TEST_SUITE_P(Errors, GoldenError, testing::ValuesIn(error_cases()),
                         [](const auto& info) { return info.param; });

TEST(GoldenErrors, CoverEnoughCases) { EXPECT_GE(error_cases().size(), 20u); }

}  // namespace
}  // namespace taylorc

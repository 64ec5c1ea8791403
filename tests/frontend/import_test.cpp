// Imports: files shared between models, included once, relative paths.
#include <gtest/gtest.h>

#include <filesystem>

#include "compiler/check/load.hpp"
#include "tests/frontend/expr_text.hpp"

namespace taylorc {
namespace {

const std::string kData = TAYLORC_FRONTEND_DATA_DIR;

TEST(Import, DefinitionsAreMerged) {
  const auto m = load_model_file(kData + "/fall.ode");
  EXPECT_EQ(m.name, "fall");  // the importing file's model wins
  ASSERT_EQ(m.states.size(), 2u);
  ASSERT_EQ(m.params.size(), 1u);
  EXPECT_EQ(m.params[0].name, "rho_scale");
  EXPECT_EQ(test::expr_text(m, m.states[1].der),
            "(sub (mul 9.80665 (pow (div 6371000 (add 6371000 altitude)) 2)) "
            "(div (mul (mul (mul p0 1.225) (exp (div (neg altitude) 8500))) (pow speed 2)) 2))");
}

TEST(Import, SharedFilesAreIncludedOnce) {
  // constants.ode is imported by both atmosphere.ode and gravity.ode: a second
  // inclusion would be a duplicate 'g0'.
  EXPECT_NO_THROW(load_model_file(kData + "/fall.ode"));
}

TEST(Import, ModelNameMayComeFromAnImport) {
  EXPECT_EQ(load_model_file(kData + "/unnamed.ode").name, "constants_only");
}

TEST(Import, LocationsNameTheImportedFile) {
  const auto m = load_model_file(kData + "/fall.ode");
  const auto& rho = m.states[1].der->args[1]->args[0]->args[0];
  ASSERT_TRUE(rho->loc.file);
  EXPECT_EQ(std::filesystem::path(rho->loc.file->path()).filename(), "atmosphere.ode");
}

TEST(Import, StringsImportRelativeToTheCurrentDirectory) {
  const auto cwd = std::filesystem::current_path();
  std::filesystem::current_path(kData);
  model::Model m;
  EXPECT_NO_THROW(m = load_model_string("model s\nimport \"lib/constants.ode\"\n"
                                        "state x = g0\nder x = 0"));
  std::filesystem::current_path(cwd);
  EXPECT_EQ(m.name, "s");
  EXPECT_EQ(m.states.at(0).initial->value, 9.80665);
}

TEST(Import, ErrorsInImportedFilesNameThatFile) {
  try {
    load_model_string("model s\nimport \"" + kData + "/atmosphere.ode\"\nstate x = 1\nder x = 0");
    FAIL();
  } catch (const CompileError& e) {
    // 'altitude' is not declared by this model.
    EXPECT_NE(std::string(e.what()).find("atmosphere.ode:6:"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("unknown name 'altitude'"), std::string::npos);
  }
}

TEST(Import, MissingMainFile) {
  try {
    load_model_file(kData + "/no_such_file.ode");
    FAIL();
  } catch (const CompileError& e) {
    EXPECT_EQ(std::string(e.what()), "error: cannot open '" + kData + "/no_such_file.ode'");
  }
}

TEST(Import, DirectoryIsNotAFile) {
  EXPECT_THROW(load_model_file(kData), CompileError);
  EXPECT_THROW(load_model_string("model m\nimport \"" + kData + "\""), CompileError);
}

}  // namespace
}  // namespace taylorc

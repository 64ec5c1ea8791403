#include "compiler/check/imports.hpp"

#include <fstream>
#include <set>

#include "compiler/parse/parser.hpp"
#include "compiler/parse/prescan.hpp"

namespace taylorc::check {

namespace fs = std::filesystem;

std::optional<std::string> read_text_file(const fs::path& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) return std::nullopt;
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  // Read one byte past the limit at most: enough for check_text to report an
  // oversized file without reading all of it.
  std::string text;
  char buffer[1 << 16];
  while (in && text.size() <= parse::kMaxFileSize) {
    in.read(buffer, sizeof buffer);
    text.append(buffer, static_cast<std::size_t>(in.gcount()));
  }
  if (in.bad()) return std::nullopt;
  return text;
}

namespace {

// Expands imports depth first, in place, each file once (a file imported
// twice, e.g. a shared atmosphere, contributes its declarations once).
class Importer {
 public:
  explicit Importer(Program& program) : program_(program) {}

  // Includes `file` (found in `dir`, identified by `key`) and returns the
  // model declaration that names it: its own, else its first import's.
  Located<ast::ModelDecl> include(const SourceFilePtr& file, const fs::path& dir, const fs::path& key) {
    auto& module = *program_.modules.emplace_back(std::make_unique<ast::Module>(parse::parse(file)));
    if (stack_.empty() && module.declarations.empty())
      throw CompileError(SourceLoc{file, 0}, "empty model: expecting a 'model NAME' declaration");

    stack_.push_back({key, file->path()});
    Located<ast::ModelDecl> own, imported;
    for (const auto& decl : module.declarations) {
      if (const auto* m = boost::get<ast::ModelDecl>(&decl)) {
        if (own.decl) throw duplicate_model(own, {m, file});
        own = {m, file};
      } else if (const auto* import = boost::get<ast::ImportDecl>(&decl)) {
        auto named = follow({import, file}, dir);
        if (!imported.decl) imported = named;
      } else {
        program_.declarations.push_back({&decl, file});
      }
    }
    stack_.pop_back();
    done_.insert(key);
    return own.decl ? own : imported;
  }

 private:
  struct Frame {
    fs::path key;
    std::string display;
  };

  Located<ast::ModelDecl> follow(const Located<ast::ImportDecl>& import, const fs::path& dir) {
    const SourceLoc loc = import.loc(*import.decl);
    const fs::path written(import.decl->path);
    if (written.empty()) throw CompileError(loc, "empty file name in 'import'");

    const fs::path actual = written.is_absolute() ? written : dir / written;
    // Shown relative to the importer's displayed path, as the user wrote it.
    const std::string display =
        written.is_absolute()
            ? written.generic_string()
            : (fs::path(import.file->path()).parent_path() / written).lexically_normal().generic_string();

    std::error_code ec;
    fs::path key = fs::weakly_canonical(actual, ec);
    if (ec) key = actual.lexically_normal();

    for (std::size_t i = 0; i < stack_.size(); ++i) {
      if (stack_[i].key != key) continue;
      std::string chain;
      for (std::size_t k = i; k < stack_.size(); ++k) chain += stack_[k].display + " -> ";
      throw CompileError(loc, "import cycle: " + chain + display);
    }
    if (done_.count(key)) return {};
    if (static_cast<int>(stack_.size()) >= kMaxImportDepth)
      throw CompileError(loc, "imports nested too deeply (the limit is " + std::to_string(kMaxImportDepth) + " files)");

    auto text = read_text_file(actual);
    if (!text) throw CompileError(loc, "cannot open '" + import.decl->path + "'");
    return include(std::make_shared<SourceFile>(display, std::move(*text)), actual.parent_path(), key);
  }

  static CompileError duplicate_model(const Located<ast::ModelDecl>& first, const Located<ast::ModelDecl>& second) {
    return CompileError(second.loc(*second.decl),
                        "duplicate 'model' declaration (first at " + position_text(first.loc(*first.decl)) + ")");
  }

  Program& program_;
  std::vector<Frame> stack_;
  std::set<fs::path> done_;
};

}  // namespace

Program load_program(const SourceFilePtr& main, const fs::path& main_dir, const fs::path& main_key) {
  Program program;
  program.main = main;
  program.model = Importer(program).include(main, main_dir, main_key);
  return program;
}

}  // namespace taylorc::check

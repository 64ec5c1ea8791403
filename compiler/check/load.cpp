#include "compiler/check/load.hpp"

#include <filesystem>
#include <new>

#include "compiler/check/checker.hpp"
#include "compiler/check/imports.hpp"

namespace taylorc {

namespace {

namespace fs = std::filesystem;

// Whatever goes wrong inside, the caller gets a CompileError with a message.
template <typename F>
model::Model guarded(F&& f) {
  try {
    return f();
  } catch (const CompileError&) {
    throw;
  } catch (const std::bad_alloc&) {
    throw CompileError(SourceLoc{}, "out of memory");
  } catch (const std::exception& e) {
    throw CompileError(SourceLoc{}, std::string("internal error: ") + e.what());
  } catch (...) {
    throw CompileError(SourceLoc{}, "internal error: unknown exception");
  }
}

model::Model load(const SourceFilePtr& file, const fs::path& dir, const fs::path& key) {
  return check::check_program(check::load_program(file, dir, key));
}

}  // namespace

model::Model load_model_file(const std::string& path) {
  return guarded([&] {
    auto text = check::read_text_file(path);
    if (!text) throw CompileError(SourceLoc{}, "cannot open '" + path + "'");
    std::error_code ec;
    fs::path key = fs::weakly_canonical(path, ec);
    if (ec) key = fs::path(path).lexically_normal();
    return load(std::make_shared<SourceFile>(path, std::move(*text)), fs::path(path).parent_path(), key);
  });
}

model::Model load_model_string(const std::string& text, const std::string& display_path) {
  return guarded([&] { return load(std::make_shared<SourceFile>(display_path, text), fs::path(), fs::path()); });
}

}  // namespace taylorc

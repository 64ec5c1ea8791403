// Shared pieces of the disk-cache tests: a private temporary cache directory
// per test (and process: ctest runs tests in parallel processes), its
// entries, and a compilation as a new process would do it.
#pragma once

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "compiler/backend/llvm/kernel_cache.hpp"

namespace taylorc::test {

class TempCacheDir {
 public:
  TempCacheDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = std::filesystem::path(::testing::TempDir()) /
            ("taylorc-cache-" + std::to_string(::getpid()) + "-" + info->test_suite_name() + "-" + info->name());
    std::filesystem::remove_all(path_);
  }
  ~TempCacheDir() {
    std::error_code ec;
    std::filesystem::permissions(path_, std::filesystem::perms::owner_all, ec);  // chmod'ed by a test
    std::filesystem::remove_all(path_, ec);
  }
  TempCacheDir(const TempCacheDir&) = delete;
  TempCacheDir& operator=(const TempCacheDir&) = delete;

  const std::filesystem::path& path() const { return path_; }

  // The entries (*.tjo), and everything else (temporary files) apart.
  std::vector<std::filesystem::path> entries() const { return files(true); }
  std::vector<std::filesystem::path> others() const { return files(false); }

 private:
  std::vector<std::filesystem::path> files(bool tjo) const {
    std::vector<std::filesystem::path> out;
    std::error_code ec;
    for (std::filesystem::directory_iterator it(path_, ec), end; !ec && it != end; it.increment(ec))
      if ((it->path().extension() == ".tjo") == tjo) out.push_back(it->path());
    return out;
  }
  std::filesystem::path path_;
};

inline JitOptions disk_options(const std::filesystem::path& dir, JitShape shape = JitShape::Unrolled, int order = 11) {
  JitOptions o;
  o.shape = shape;
  o.order = order;
  o.cache_dir = dir.string();
  return o;
}

// A fresh in-memory cache, as in a new process.
inline std::shared_ptr<const JitKernel<double>> compile_fresh(const model::Model& m, const JitOptions& o) {
  JitCompiler compiler;
  return compiler.get<double>(m, o);
}

inline unsigned mode_of(const std::filesystem::path& p) {
  struct stat st {};
  EXPECT_EQ(::lstat(p.c_str(), &st), 0) << p;
  return st.st_mode & 07777;
}

// How often `needle` occurs in `haystack`.
inline int count_of(const std::string& haystack, const std::string& needle) {
  int n = 0;
  for (auto pos = haystack.find(needle); pos != std::string::npos; pos = haystack.find(needle, pos + needle.size()))
    ++n;
  return n;
}

}  // namespace taylorc::test

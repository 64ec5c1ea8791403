// The disk cache holds machine code that later runs load and execute, so it
// is used only where nobody else can write (docs/jit-cache.md): a new
// directory is 0700 and entries 0600 whatever the umask; a directory or an
// entry that is group/world-writable, owned by another user or (an entry) a
// symbolic link is refused with one warning, and the kernel compiled in
// memory is used.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>

#include "cache_test_support.hpp"
#include "compiler/backend/interp/interpreter.hpp"
#include "compiler/check/load.hpp"
#include "jit_test_support.hpp"

namespace taylorc {
namespace {

namespace fs = std::filesystem;
using test::count_of;
using test::mode_of;

constexpr uid_t kNobody = 65534;

class JitCacheTrust : public ::testing::Test {
 protected:
  void SetUp() override {
    ::unsetenv("TAYLORC_CACHE");
    model_ = load_model_file(test::model_path("kepler"));
  }

  // Compiles both shapes (two would-be entries) with fresh compilers and
  // returns the captured stderr; each kernel must be correct.
  std::string compile_both_shapes(const fs::path& dir) const {
    ::testing::internal::CaptureStderr();
    for (JitShape shape : {JitShape::Unrolled, JitShape::Compact}) expect_correct(*compile(dir, shape));
    return ::testing::internal::GetCapturedStderr();
  }
  std::shared_ptr<const JitKernel<double>> compile(const fs::path& dir, JitShape shape = JitShape::Unrolled) const {
    return test::compile_fresh(model_, test::disk_options(dir, shape));
  }
  void expect_correct(const Kernel<double>& k) const {
    const auto ref = make_interpreter<double>(model_);
    const auto c =
        test::compare_tapes(test::tape_of<double>(k, 11), test::tape_of<double>(*ref, 11), ref->info().n_vars, 11);
    EXPECT_EQ(c.bitwise_equal, c.coefficients);
  }
  // The directory is refused once for both compilations, nothing is written.
  void expect_refused(const fs::path& dir, const std::string& why) const {
    const std::string err = compile_both_shapes(dir);
    EXPECT_EQ(count_of(err, "taylorc: warning: cache directory " + dir.string() + " is not safe (" + why +
                                "); compiling in memory"),
              1)
        << err;
    EXPECT_EQ(count_of(err, "warning"), 1) << err;
    std::error_code ec;
    EXPECT_TRUE(fs::is_empty(dir, ec)) << dir;
  }

  model::Model model_;
  test::TempCacheDir cache_;
};

TEST_F(JitCacheTrust, NewDirectoryIsPrivateAndEntriesToo) {
  const fs::path dir = cache_.path() / "nested" / "cache";
  const mode_t old = ::umask(0);  // what the process's umask would allow is not what decides
  const std::string err = compile_both_shapes(dir);
  ::umask(old);
  EXPECT_EQ(err.find("warning"), std::string::npos) << err;
  EXPECT_EQ(mode_of(dir), 0700u);
  ASSERT_EQ(cache_.entries().size(), 0u);  // the entries are in dir, not in its grandparent
  std::size_t n = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    EXPECT_EQ(e.path().extension(), ".tjo") << e.path();
    EXPECT_EQ(mode_of(e.path()), 0600u) << e.path();
    ++n;
  }
  EXPECT_EQ(n, 2u);
  EXPECT_EQ(compile(dir)->stats().cache, JitCacheHit::Disk);
}

TEST_F(JitCacheTrust, WorldWritableDirectoryIsRefused) {
  fs::create_directories(cache_.path());
  ASSERT_EQ(::chmod(cache_.path().c_str(), 0777), 0);
  expect_refused(cache_.path(), "world-writable");
}

TEST_F(JitCacheTrust, GroupWritableDirectoryIsRefused) {
  fs::create_directories(cache_.path());
  ASSERT_EQ(::chmod(cache_.path().c_str(), 0770), 0);
  expect_refused(cache_.path(), "group-writable");
}

TEST_F(JitCacheTrust, StickyWorldWritableDirectoryIsRefused) {  // as /tmp itself
  fs::create_directories(cache_.path());
  ASSERT_EQ(::chmod(cache_.path().c_str(), 01777), 0);
  expect_refused(cache_.path(), "world-writable");
}

TEST_F(JitCacheTrust, DirectoryOfAnotherUserIsRefused) {
  if (::geteuid() != 0) GTEST_SKIP() << "needs root to give a directory to another user";
  fs::create_directories(cache_.path());
  ASSERT_EQ(::chmod(cache_.path().c_str(), 0700), 0);
  ASSERT_EQ(::chown(cache_.path().c_str(), kNobody, kNobody), 0);
  expect_refused(cache_.path(), "owned by uid 65534, not by uid 0");
}

TEST_F(JitCacheTrust, ExistingPrivateDirectoryIsUsedAsItIs) {
  fs::create_directories(cache_.path());
  ASSERT_EQ(::chmod(cache_.path().c_str(), 0755), 0);  // readable by others is fine, writable is not
  const std::string err = compile_both_shapes(cache_.path());
  EXPECT_EQ(err.find("warning"), std::string::npos) << err;
  EXPECT_EQ(cache_.entries().size(), 2u);
  EXPECT_EQ(mode_of(cache_.path()), 0755u);  // not changed behind the user's back
}

TEST_F(JitCacheTrust, RegularFileInsteadOfDirectoryIsRefused) {
  fs::create_directories(cache_.path());
  const fs::path file = cache_.path() / "not-a-dir";
  std::ofstream(file) << "x";
  const std::string err = compile_both_shapes(file);
  EXPECT_EQ(count_of(err, "taylorc: warning: cache directory " + file.string() + " is not usable ("), 1) << err;
  EXPECT_EQ(count_of(err, "warning"), 1) << err;
}

class JitCacheEntryTrust : public JitCacheTrust {
 protected:
  // One valid entry, then `damage` to its permissions; the next compilation
  // must refuse it, rebuild and leave a private entry that loads.
  void expect_entry_refused(const std::function<void(const fs::path&)>& damage, const std::string& why) {
    ASSERT_EQ(compile(cache_.path())->stats().cache, JitCacheHit::None);
    ASSERT_EQ(cache_.entries().size(), 1u);
    const fs::path entry = cache_.entries().front();
    damage(entry);
    ::testing::internal::CaptureStderr();
    const auto k = compile(cache_.path());
    const std::string err = ::testing::internal::GetCapturedStderr();
    EXPECT_EQ(k->stats().cache, JitCacheHit::None);
    EXPECT_EQ(count_of(err, "taylorc: warning: cache entry " + entry.string() + " is not safe (" + why +
                                "); not loaded, rebuilding"),
              1)
        << err;
    expect_correct(*k);
    EXPECT_EQ(mode_of(entry), 0600u);  // replaced by a private one
    EXPECT_EQ(compile(cache_.path())->stats().cache, JitCacheHit::Disk);
  }
};

TEST_F(JitCacheEntryTrust, WorldWritableEntryIsNotLoaded) {
  expect_entry_refused([](const fs::path& p) { ASSERT_EQ(::chmod(p.c_str(), 0666), 0); }, "world-writable");
}

TEST_F(JitCacheEntryTrust, GroupWritableEntryIsNotLoaded) {
  expect_entry_refused([](const fs::path& p) { ASSERT_EQ(::chmod(p.c_str(), 0620), 0); }, "group-writable");
}

TEST_F(JitCacheEntryTrust, EntryOfAnotherUserIsNotLoaded) {
  if (::geteuid() != 0) GTEST_SKIP() << "needs root to give a file to another user";
  expect_entry_refused([](const fs::path& p) { ASSERT_EQ(::chown(p.c_str(), kNobody, kNobody), 0); },
                       "owned by uid 65534, not by uid 0");
}

TEST_F(JitCacheEntryTrust, SymbolicLinkEntryIsNotFollowed) {
  // A link to a perfectly valid entry elsewhere: whoever made the link chose the code.
  expect_entry_refused(
      [&](const fs::path& p) {
        const fs::path elsewhere = cache_.path().string() + "-elsewhere.tjo";
        fs::rename(p, elsewhere);
        fs::create_symlink(elsewhere, p);
      },
      "a symbolic link");
  fs::remove(cache_.path().string() + "-elsewhere.tjo");
}

}  // namespace
}  // namespace taylorc

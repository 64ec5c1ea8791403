// A cache directory that cannot be written (read-only, or the disk full)
// degrades to compiling in memory: correct kernels, one warning per process,
// no half-written file left behind. Each case runs in a child process (a
// gtest death test) because it changes the process's user or file size limit.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "cache_test_support.hpp"
#include "compiler/backend/interp/interpreter.hpp"
#include "compiler/check/load.hpp"
#include "jit_test_support.hpp"

namespace taylorc {
namespace {

namespace fs = std::filesystem;

constexpr uid_t kNobody = 65534;

// Writes beyond `bytes` fail with EFBIG (instead of the default SIGXFSZ).
void limit_file_size(rlim_t bytes) {
  std::signal(SIGXFSZ, SIG_IGN);
  const rlimit limit{bytes, bytes};
  if (::setrlimit(RLIMIT_FSIZE, &limit) != 0) std::exit(2);
}

class JitCacheDegrades : public ::testing::Test {
 protected:
  void SetUp() override {
    ::unsetenv("TAYLORC_CACHE");
    GTEST_FLAG_SET(death_test_style, "threadsafe");  // a clean child: LLVM may have threads
    model_ = load_model_file(test::model_path("kepler"));
  }

  // In the child: compiles both shapes twice with fresh compilers; exits 0
  // if every kernel is bit-identical to the interpreter, `warning` was said
  // exactly once and nothing else was, and no file was left in the cache.
  [[noreturn]] void compile_and_exit(const std::string& warning) const {
    // stderr into a pipe: a file would be cut by the size limit too.
    int fds[2];
    if (::pipe(fds) != 0) std::exit(2);
    const int saved = ::dup(2);
    ::dup2(fds[1], 2);
    ::close(fds[1]);
    bool correct = true;
    const auto ref = make_interpreter<double>(model_);
    for (int round = 0; round < 2; ++round)
      for (JitShape shape : {JitShape::Unrolled, JitShape::Compact}) {
        const auto k = test::compile_fresh(model_, test::disk_options(cache_.path(), shape));
        const auto c =
            test::compare_tapes(test::tape_of<double>(*k, 11), test::tape_of<double>(*ref, 11), ref->info().n_vars, 11);
        correct = correct && c.bitwise_equal == c.coefficients && k->stats().cache != JitCacheHit::Disk;
      }
    std::fflush(stderr);
    ::dup2(saved, 2);
    std::string err;
    char buf[4096];
    for (ssize_t n; (n = ::read(fds[0], buf, sizeof buf)) > 0;) err.append(buf, static_cast<std::size_t>(n));
    const bool once = test::count_of(err, warning) == 1 && test::count_of(err, "taylorc: warning") == 1;
    const bool empty = cache_.entries().empty() && cache_.others().empty();
    std::fprintf(stderr, "correct %d, warned once %d, nothing left %d\n%s", correct, once, empty, err.c_str());
    std::error_code ec;  // the child's own directory (it ran the test's set-up)
    fs::permissions(cache_.path(), fs::perms::owner_all, ec);
    fs::remove_all(cache_.path(), ec);
    std::exit(correct && once && empty ? 0 : 1);
  }

  model::Model model_;
  test::TempCacheDir cache_;
};

TEST_F(JitCacheDegrades, ReadOnlyDirectoryCompilesInMemory) {
  fs::create_directories(cache_.path());
  ASSERT_EQ(::chmod(cache_.path().c_str(), 0500), 0);
  const std::string warning = "taylorc: warning: cannot write the cache directory " + cache_.path().string() +
                              " (Permission denied); compiling in memory";
  EXPECT_EXIT(
      {
        // root writes anywhere: be an ordinary user that owns the (read-only) directory.
        if (::geteuid() == 0 &&
            (::chown(cache_.path().c_str(), kNobody, kNobody) != 0 || ::setgid(kNobody) != 0 || ::setuid(kNobody) != 0))
          std::exit(2);
        compile_and_exit(warning);
      },
      ::testing::ExitedWithCode(0), "correct 1, warned once 1, nothing left 1");
}

TEST_F(JitCacheDegrades, FullDiskCompilesInMemory) {
  fs::create_directories(cache_.path());
  // A file size limit below one entry: every write fails part-way (EFBIG),
  // as on a full disk (ENOSPC), after the header is written.
  const std::string warning = "taylorc: warning: cannot write the cache directory " + cache_.path().string() +
                              " (File too large); compiling in memory";
  EXPECT_EXIT(
      {
        limit_file_size(100);
        compile_and_exit(warning);
      },
      ::testing::ExitedWithCode(0), "correct 1, warned once 1, nothing left 1");
}

}  // namespace
}  // namespace taylorc

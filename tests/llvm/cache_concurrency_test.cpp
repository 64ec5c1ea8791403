// Many processes and threads on one cold disk cache at once: every one
// succeeds with the same kernel, no torn or half-written entry is ever read
// (entries are renamed into place when complete), and one entry per key
// remains, which the next process loads.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "cache_test_support.hpp"
#include "compiler/backend/llvm/disk_cache.hpp"
#include "jit_test_support.hpp"

extern char** environ;

namespace taylorc {
namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

struct Child {
  pid_t pid = -1;
  fs::path out, err;
  int rc = -1;
};

// `taylorc ARGS` with TAYLORC_CACHE=cache, stdout and stderr to files.
Child spawn_taylorc(const std::vector<std::string>& args, const fs::path& cache, const fs::path& stem) {
  Child r;
  r.out = stem.string() + ".out";
  r.err = stem.string() + ".err";
  std::vector<std::string> env_text{"TAYLORC_CACHE=" + cache.string()};
  for (char** e = environ; *e; ++e)
    if (std::string(*e).rfind("TAYLORC_CACHE", 0) != 0) env_text.emplace_back(*e);
  std::vector<char*> env, argv{const_cast<char*>(TAYLORC_EXE)};
  for (auto& e : env_text) env.push_back(e.data());
  env.push_back(nullptr);
  std::vector<std::string> args_copy = args;
  for (auto& a : args_copy) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, r.out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  posix_spawn_file_actions_addopen(&actions, 2, r.err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  EXPECT_EQ(posix_spawn(&r.pid, TAYLORC_EXE, &actions, nullptr, argv.data(), env.data()), 0);
  posix_spawn_file_actions_destroy(&actions);
  return r;
}

void wait_for(Child& r) {
  int status = 0;
  ASSERT_EQ(::waitpid(r.pid, &status, 0), r.pid);
  r.rc = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::vector<std::string> jet_args(const std::string& backend, const std::string& shape) {
  return {"jet",      test::model_path("kepler"), "--order", "11", "--json", "--backend", backend, "--shape", shape,
          "--verbose"};
}

TEST(JitCacheConcurrency, ProcessesCompilingIntoOneColdCacheAllAgree) {
  test::TempCacheDir cache;
  const fs::path logs = cache.path().string() + "-logs";
  fs::create_directories(logs);
  constexpr int kPerShape = 6;
  for (const std::string shape : {"unrolled", "compact"}) {
    Child interp = spawn_taylorc(jet_args("interp", shape), cache.path(), logs / ("interp-" + shape));
    wait_for(interp);
    ASSERT_EQ(interp.rc, 0) << slurp(interp.err);
    const std::string expected = slurp(interp.out);
    ASSERT_FALSE(expected.empty());

    std::vector<Child> runs;
    for (int i = 0; i < kPerShape; ++i)
      runs.push_back(spawn_taylorc(jet_args("jit", shape), cache.path(), logs / (shape + std::to_string(i))));
    int cold = 0;
    for (Child& r : runs) {
      wait_for(r);
      const std::string err = slurp(r.err);
      EXPECT_EQ(r.rc, 0) << err;
      EXPECT_EQ(slurp(r.out), expected) << "bit-identical to the interpreter, whoever compiled";
      EXPECT_EQ(err.find("warning"), std::string::npos) << err;  // no corrupt or torn entry seen
      cold += err.find("cache: miss") != std::string::npos;
    }
    EXPECT_GE(cold, 1);
    Child after = spawn_taylorc(jet_args("jit", shape), cache.path(), logs / ("after-" + shape));
    wait_for(after);
    EXPECT_NE(slurp(after.err).find("cache: disk"), std::string::npos) << slurp(after.err);
    EXPECT_EQ(slurp(after.out), expected);
  }
  EXPECT_EQ(cache.entries().size(), 2u);  // one per shape
  EXPECT_TRUE(cache.others().empty());    // no temporary file left
  fs::remove_all(logs);
}

// Threads writing one key while others read it, directly on DiskCache: a
// reader finds no entry or the whole one, never a damaged one (which would
// print a warning and return nothing).
TEST(JitCacheConcurrency, ReadersNeverSeeAPartialEntry) {
  test::TempCacheDir cache;
  fs::create_directories(cache.path());
  const llvm_backend::DiskCache disk(cache.path(), 1u << 30);
  llvm_backend::CacheKey key;
  key.digest.fill(7);
  const llvm_backend::DiskEntry entry{std::string(256 * 1024, 'x') + "end", 42};
  std::atomic<int> complete{0}, wrong{0};
  std::atomic<bool> stored{false};
  ::testing::internal::CaptureStderr();
  std::vector<std::thread> threads;
  for (int w = 0; w < 3; ++w)
    threads.emplace_back([&] {
      for (int i = 0; i < 40; ++i) {
        disk.store(key, "model", entry);
        stored = true;
      }
    });
  for (int r = 0; r < 3; ++r)
    threads.emplace_back([&] {
      for (int i = 0; i < 200; ++i) {
        const bool before = stored;
        const auto got = disk.load(key, "model");
        if (got && got->object == entry.object && got->ir_instructions == 42) ++complete;
        else if (got || before) ++wrong;  // once stored, an entry is always there
      }
    });
  for (auto& t : threads) t.join();
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(wrong, 0);
  EXPECT_GT(complete, 0);
  EXPECT_TRUE(err.empty()) << err;
  EXPECT_EQ(cache.entries().size(), 1u);
  EXPECT_TRUE(cache.others().empty());
}

}  // namespace
}  // namespace taylorc

// The size bound of the disk cache: TAYLORC_CACHE_MAX_MB, least recently
// used entries evicted first (a load counts as a use), the entry just
// written always kept, temporary files of dead writers cleaned up.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "cache_test_support.hpp"
#include "compiler/backend/llvm/cache_directory.hpp"
#include "compiler/backend/llvm/disk_cache.hpp"
#include "compiler/check/load.hpp"
#include "jit_test_support.hpp"

namespace taylorc {
namespace {

namespace fs = std::filesystem;
using llvm_backend::CacheKey;
using llvm_backend::DiskCache;
using llvm_backend::DiskEntry;

CacheKey key_of(int i) {
  CacheKey k;
  k.digest.fill(static_cast<std::uint8_t>(i));
  return k;
}

DiskEntry payload(int i) {
  return DiskEntry{std::string(1000, static_cast<char>('a' + i)), static_cast<std::size_t>(i)};
}

class JitCacheEviction : public ::testing::Test {
 protected:
  void SetUp() override {
    ::unsetenv("TAYLORC_CACHE_MAX_MB");
    fs::create_directories(cache_.path());
  }
  // Room for three 1080-byte entries (header + payload), not four.
  DiskCache cache() const { return DiskCache(cache_.path(), 3 * 1080 + 500); }
  void set_age(const fs::path& p, int seconds_ago) const {
    fs::last_write_time(p, fs::file_time_type::clock::now() - std::chrono::seconds(seconds_ago));
  }
  test::TempCacheDir cache_;
};

TEST_F(JitCacheEviction, LeastRecentlyUsedGoesFirst) {
  const DiskCache c = cache();
  for (int i = 0; i < 3; ++i) c.store(key_of(i), "m", payload(i));
  ASSERT_EQ(cache_.entries().size(), 3u);
  // Written in the order 0, 1, 2 (an hour apart), then 0 used again.
  for (int i = 0; i < 3; ++i) set_age(c.entry_path(key_of(i), "m"), 3600 * (3 - i));
  ASSERT_TRUE(c.load(key_of(0), "m").has_value());
  c.store(key_of(3), "m", payload(3));
  EXPECT_EQ(cache_.entries().size(), 3u);
  EXPECT_FALSE(c.load(key_of(1), "m").has_value());  // the least recently used
  for (int i : {0, 2, 3}) {
    const auto e = c.load(key_of(i), "m");
    ASSERT_TRUE(e.has_value()) << i;
    EXPECT_EQ(e->object, payload(i).object);
  }
}

TEST_F(JitCacheEviction, EntryLargerThanTheBoundIsKeptAlone) {
  const DiskCache c(cache_.path(), 100);
  c.store(key_of(0), "m", payload(0));
  c.store(key_of(1), "m", payload(1));
  ASSERT_EQ(cache_.entries().size(), 1u);
  EXPECT_TRUE(c.load(key_of(1), "m").has_value());
}

TEST_F(JitCacheEviction, DeadWritersTemporaryFilesAreRemoved) {
  const fs::path old_tmp = cache_.path() / "m-0123.tjo.tmp.AbCdEf", fresh_tmp = cache_.path() / "m-4567.tjo.tmp.GhIjKl";
  std::ofstream(old_tmp) << "half an entry";
  std::ofstream(fresh_tmp) << "being written now";
  set_age(old_tmp, 2 * 3600);
  cache().store(key_of(0), "m", payload(0));
  EXPECT_FALSE(fs::exists(old_tmp));
  EXPECT_TRUE(fs::exists(fresh_tmp));  // perhaps another process's write in progress
}

TEST_F(JitCacheEviction, OtherFilesAreLeftAlone) {
  const fs::path note = cache_.path() / "README";
  std::ofstream(note) << std::string(10000, 'x');
  set_age(note, 10 * 3600);
  DiskCache(cache_.path(), 100).store(key_of(0), "m", payload(0));
  EXPECT_TRUE(fs::exists(note));
}

TEST_F(JitCacheEviction, BoundFromTheEnvironment) {
  EXPECT_EQ(llvm_backend::cache_max_bytes(), 256u << 20);  // the default
  ::setenv("TAYLORC_CACHE_MAX_MB", "0.5", 1);
  EXPECT_EQ(llvm_backend::cache_max_bytes(), 512u << 10);
  ::setenv("TAYLORC_CACHE_MAX_MB", "1000", 1);
  EXPECT_EQ(llvm_backend::cache_max_bytes(), 1000ull << 20);
  for (const char* bad : {"lots", "0", "-5", "12MB", "nan"}) {
    ::setenv("TAYLORC_CACHE_MAX_MB", bad, 1);
    ::testing::internal::CaptureStderr();
    EXPECT_EQ(llvm_backend::cache_max_bytes(), 256u << 20) << bad;
    const std::string err = ::testing::internal::GetCapturedStderr();
    EXPECT_LE(test::count_of(err, "TAYLORC_CACHE_MAX_MB"), 1) << err;  // once per process
  }
  ::unsetenv("TAYLORC_CACHE_MAX_MB");
}

// Through the compiler: with a bound of a few bytes only the newest entry stays,
// and every kernel still compiles (the evicted ones again, from scratch).
TEST_F(JitCacheEviction, CompilerHonoursTheBound) {
  ::setenv("TAYLORC_CACHE_MAX_MB", "0.000001", 1);
  const model::Model m = load_model_file(test::model_path("kepler"));
  const auto a = test::compile_fresh(m, test::disk_options(cache_.path(), JitShape::Unrolled));
  const auto b = test::compile_fresh(m, test::disk_options(cache_.path(), JitShape::Compact));
  EXPECT_EQ(cache_.entries().size(), 1u);
  EXPECT_EQ(test::compile_fresh(m, test::disk_options(cache_.path(), JitShape::Compact))->stats().cache,
            JitCacheHit::Disk);
  EXPECT_EQ(test::compile_fresh(m, test::disk_options(cache_.path(), JitShape::Unrolled))->stats().cache,
            JitCacheHit::None);
  ::unsetenv("TAYLORC_CACHE_MAX_MB");
}

}  // namespace
}  // namespace taylorc

// The on-disk cache: hits across compiler instances (as across processes),
// and damaged entries (truncated, flipped bytes, stale) detected, reported
// and rebuilt, never loaded.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <thread>

#include "compiler/backend/interp/interpreter.hpp"
#include "compiler/backend/llvm/kernel_cache.hpp"
#include "compiler/check/load.hpp"
#include "jit_test_support.hpp"

namespace taylorc {
namespace {

namespace fs = std::filesystem;

class JitDiskCache : public ::testing::Test {
 protected:
  void SetUp() override {
    ::unsetenv("TAYLORC_CACHE");  // "off" there would disable what is tested
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::path(::testing::TempDir()) / ("taylorc-jit-cache-" + std::to_string(::getpid()) + "-" + info->name());
    fs::remove_all(dir_);
    model_ = load_model_file(test::model_path("kepler"));
  }
  void TearDown() override { fs::remove_all(dir_); }

  JitOptions options(JitShape shape = JitShape::Unrolled) const {
    JitOptions o;
    o.shape = shape;
    o.order = 11;
    o.cache_dir = dir_.string();
    return o;
  }
  // A fresh in-memory cache, as in a new process.
  std::shared_ptr<const JitKernel<double>> compile_fresh(JitShape shape = JitShape::Unrolled) const {
    JitCompiler compiler;
    return compiler.get<double>(model_, options(shape));
  }
  std::vector<fs::path> entries() const {
    std::vector<fs::path> out;
    for (const auto& e : fs::directory_iterator(dir_)) out.push_back(e.path());
    return out;
  }
  fs::path only_entry() const {
    const auto all = entries();
    EXPECT_EQ(all.size(), 1u);
    return all.empty() ? fs::path() : all.front();
  }
  void expect_correct(const Kernel<double>& k) const {
    const auto ref = make_interpreter<double>(model_);
    const auto c =
        test::compare_tapes(test::tape_of<double>(k, 11), test::tape_of<double>(*ref, 11), ref->info().n_vars, 11);
    EXPECT_EQ(c.bitwise_equal, c.coefficients);
  }
  // Damages the single entry, then expects the warning, a rebuild with
  // correct results, and a healthy entry afterwards.
  void expect_rebuilt_after(const std::function<void(const fs::path&)>& damage, const std::string& why) {
    ASSERT_EQ(compile_fresh()->stats().cache, JitCacheHit::None);
    const fs::path entry = only_entry();
    damage(entry);
    ::testing::internal::CaptureStderr();
    const auto rebuilt = compile_fresh();
    const std::string err = ::testing::internal::GetCapturedStderr();
    EXPECT_EQ(rebuilt->stats().cache, JitCacheHit::None);
    EXPECT_NE(err.find("taylorc: warning: cache entry " + entry.string() + " is corrupt"), std::string::npos) << err;
    EXPECT_NE(err.find(why), std::string::npos) << err;
    EXPECT_NE(err.find("rebuilding"), std::string::npos) << err;
    expect_correct(*rebuilt);
    EXPECT_EQ(compile_fresh()->stats().cache, JitCacheHit::Disk);
  }

  fs::path dir_;
  model::Model model_;
};

void flip_byte(const fs::path& p, std::streamoff offset) {
  std::fstream f(p, std::ios::in | std::ios::out | std::ios::binary);
  f.seekg(offset);
  char c = 0;
  f.get(c);
  f.seekp(offset);
  f.put(static_cast<char>(c ^ 0x20));
}

TEST_F(JitDiskCache, SecondCompilerLoadsFromDisk) {
  for (JitShape shape : {JitShape::Unrolled, JitShape::Compact}) {
    const auto cold = compile_fresh(shape);
    EXPECT_EQ(cold->stats().cache, JitCacheHit::None);
    const auto warm = compile_fresh(shape);
    EXPECT_EQ(warm->stats().cache, JitCacheHit::Disk);
    EXPECT_EQ(warm->stats().ir_instructions, cold->stats().ir_instructions);
    std::printf("[ info ] kepler %s order 11: cold %.1f ms, from disk %.1f ms\n", to_string(shape),
                cold->stats().compile_ms, warm->stats().compile_ms);
    expect_correct(*warm);
  }
  EXPECT_EQ(entries().size(), 2u);
}

TEST_F(JitDiskCache, MemoryHitWithinOneCompiler) {
  JitCompiler compiler;
  const auto a = compiler.get<double>(model_, options());
  const auto b = compiler.get<double>(model_, options());
  EXPECT_EQ(a->stats().cache, JitCacheHit::None);
  EXPECT_EQ(b->stats().cache, JitCacheHit::Memory);
  EXPECT_EQ(compiler.size(), 1u);
}

TEST_F(JitDiskCache, TruncatedEntryIsRebuilt) {
  expect_rebuilt_after([](const fs::path& p) { fs::resize_file(p, fs::file_size(p) / 2); }, "truncated");
}

TEST_F(JitDiskCache, EntryShorterThanItsHeaderIsRebuilt) {
  expect_rebuilt_after([](const fs::path& p) { fs::resize_file(p, 10); }, "truncated");
}

TEST_F(JitDiskCache, FlippedPayloadByteIsRebuilt) {
  expect_rebuilt_after([](const fs::path& p) { flip_byte(p, static_cast<std::streamoff>(fs::file_size(p) / 2)); },
                       "payload checksum mismatch");
}

TEST_F(JitDiskCache, FlippedHeaderByteIsRebuilt) {
  expect_rebuilt_after([](const fs::path& p) { flip_byte(p, 20); }, "header checksum mismatch");
}

TEST_F(JitDiskCache, EntryOfAnotherKeyIsStale) {
  // Another model's (valid) entry under this model's name.
  const fs::path other_dir = dir_.string() + "-other";
  {
    JitCompiler compiler;
    JitOptions o = options();
    o.cache_dir = other_dir.string();
    compiler.get<double>(load_model_file(test::model_path("pendulum")), o);
  }
  fs::path other;
  for (const auto& e : fs::directory_iterator(other_dir)) other = e.path();
  expect_rebuilt_after([&](const fs::path& p) { fs::copy_file(other, p, fs::copy_options::overwrite_existing); },
                       "stale");
  fs::remove_all(other_dir);
}

// Concurrent writers of one entry (threads here, processes in production):
// the rename makes the last complete write win; the entry stays valid.
TEST_F(JitDiskCache, ConcurrentWritersLeaveOneValidEntry) {
  std::vector<std::thread> threads;
  for (int i = 0; i < 4; ++i) threads.emplace_back([&] { compile_fresh(); });
  for (auto& t : threads) t.join();
  only_entry();
  const auto warm = compile_fresh();
  EXPECT_EQ(warm->stats().cache, JitCacheHit::Disk);
  expect_correct(*warm);
}

// Auto compiles the Compact shape for a model whose unrolled code is costly
// to compile, but takes the unrolled code once the disk cache holds it (an
// earlier explicit Unrolled compilation), with the same numbers.
// An unrolled kernel compiles its compact fallback only when another order
// is asked for, as an entry of its own (the one a Compact request uses).
TEST_F(JitDiskCache, TheCompactFallbackIsCompiledOnFirstUse) {
  const auto k = compile_fresh();
  EXPECT_EQ(entries().size(), 1u);
  expect_correct(*k);  // order 11: the unrolled code
  EXPECT_EQ(entries().size(), 1u);
  const auto ref = make_interpreter<double>(model_);
  const auto c =
      test::compare_tapes(test::tape_of<double>(*k, 7), test::tape_of<double>(*ref, 7), ref->info().n_vars, 7);
  EXPECT_EQ(c.bitwise_equal, c.coefficients);
  EXPECT_EQ(entries().size(), 2u);
  EXPECT_EQ(compile_fresh(JitShape::Compact)->stats().cache, JitCacheHit::Disk);
}

TEST_F(JitDiskCache, AutoTakesUnrolledCodeFromTheCache) {
  model_ = load_model_file(test::model_path("functions"));  // ~12600 sum terms at order 25
  JitOptions automatic = options(JitShape::Auto);
  automatic.order = 25;
  automatic.auto_compile_budget_s = 0.1;  // ~0.5 s cold: over it
  EXPECT_EQ(JitCompiler().get<double>(model_, automatic)->stats().shape, JitShape::Compact);
  JitOptions unrolled = automatic;
  unrolled.shape = JitShape::Unrolled;
  EXPECT_EQ(JitCompiler().get<double>(model_, unrolled)->stats().cache, JitCacheHit::None);
  const auto k = JitCompiler().get<double>(model_, automatic);
  EXPECT_EQ(k->stats().shape, JitShape::Unrolled);
  EXPECT_EQ(k->stats().cache, JitCacheHit::Disk);
  const auto ref = make_interpreter<double>(model_);
  const auto c =
      test::compare_tapes(test::tape_of<double>(*k, 25), test::tape_of<double>(*ref, 25), ref->info().n_vars, 25);
  EXPECT_EQ(c.bitwise_equal, c.coefficients);
}

}  // namespace
}  // namespace taylorc

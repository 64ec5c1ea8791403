// The batch kernels' caches (compiler/backend/llvm/batch_jit.hpp): a second
// process (here: a cleared memory cache) loads the batch object from disk;
// the lane width is in the key; a damaged entry is reported and rebuilt;
// batch_kernel_cached() says what a request would find. Each loaded kernel
// computes the cold kernel's jets bit for bit.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "compiler/backend/llvm/batch_jit.hpp"
#include "compiler/check/load.hpp"
#include "tests/batch/batch_inputs.hpp"

namespace taylorc {
namespace {

namespace fs = std::filesystem;

class BatchCache : public ::testing::Test {
 protected:
  void SetUp() override {
    ::unsetenv("TAYLORC_CACHE");  // "off" there would disable what is tested
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::path(::testing::TempDir()) / ("taylorc-batch-cache-" + std::to_string(::getpid()) + "-" + info->name());
    fs::remove_all(dir_);
    model_ = load_model_file(std::string(TAYLORC_MODELS_DIR) + "/ball.ode");
    opts_.cache_dir = dir_.string();
    clear_batch_jit_memory_cache();
  }
  void TearDown() override {
    clear_batch_jit_memory_cache();
    fs::remove_all(dir_);
  }

  // A request as from a new process (nothing in memory).
  std::shared_ptr<const BatchKernel<double>> fresh(int width) {
    clear_batch_jit_memory_cache();
    return jit_compile_batch(model_, width, opts_);
  }
  static JitCacheHit hit(const BatchKernel<double>& k) { return batch_jit_stats(k)->cache; }

  std::vector<fs::path> batch_entries() const {
    std::vector<fs::path> out;
    for (const auto& e : fs::directory_iterator(dir_))
      if (e.path().filename().string().find("_batch") != std::string::npos) out.push_back(e.path());
    return out;
  }

  // The jets of two kernels on the same lanes (branches shifted per lane),
  // compared bit for bit over the whole tape at order 7.
  static void expect_same_jets(const BatchKernel<double>& a, const BatchKernel<double>& b) {
    ASSERT_EQ(a.width(), b.width());
    const int order = 7;
    batch_test::Batch x(a.scalar(), a.width(), order, 11, batch_test::Branches::Shifted);
    batch_test::Batch y(b.scalar(), b.width(), order, 11, batch_test::Branches::Shifted);
    a.jet(x.tape.data(), order, x.in);
    b.jet(y.tape.data(), order, y.in);
    ASSERT_EQ(x.tape.size(), y.tape.size());
    EXPECT_EQ(std::memcmp(x.tape.data(), y.tape.data(), x.tape.size() * sizeof(double)), 0);
  }

  fs::path dir_;
  model::Model model_;
  JitOptions opts_;
};

TEST_F(BatchCache, SecondProcessLoadsTheObjectFromDisk) {
  const auto cold = fresh(4);
  EXPECT_EQ(hit(*cold), JitCacheHit::None);
  ASSERT_EQ(batch_entries().size(), 1u);
  EXPECT_NE(batch_entries()[0].filename().string().find("ball_batch4-"), std::string::npos);
  const auto warm = fresh(4);
  EXPECT_EQ(hit(*warm), JitCacheHit::Disk);
  EXPECT_EQ(warm->width(), 4);
  expect_same_jets(*cold, *warm);
}

TEST_F(BatchCache, SecondRequestInOneProcessIsAMemoryHit) {
  const auto a = fresh(2);
  const auto b = jit_compile_batch(model_, 2, opts_);
  EXPECT_EQ(hit(*a), JitCacheHit::None);
  EXPECT_EQ(hit(*b), JitCacheHit::Memory);
  expect_same_jets(*a, *b);
}

TEST_F(BatchCache, TheLaneWidthIsInTheKey) {
  const auto w2 = fresh(2);
  const auto w8 = fresh(8);
  EXPECT_EQ(hit(*w8), JitCacheHit::None);  // not W = 2's object
  EXPECT_EQ(batch_entries().size(), 2u);
  const auto again = fresh(2);
  EXPECT_EQ(hit(*again), JitCacheHit::Disk);
  EXPECT_EQ(again->width(), 2);
  expect_same_jets(*w2, *again);
}

TEST_F(BatchCache, DamagedEntryIsReportedAndRebuilt) {
  const auto cold = fresh(4);
  ASSERT_EQ(batch_entries().size(), 1u);
  const fs::path entry = batch_entries()[0];
  {
    std::fstream f(entry, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(static_cast<std::streamoff>(fs::file_size(entry) / 2));
    f.put('\x5a');
  }
  ::testing::internal::CaptureStderr();
  const auto rebuilt = fresh(4);
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(hit(*rebuilt), JitCacheHit::None);
  EXPECT_NE(err.find("taylorc: warning: cache entry " + entry.string() + " is corrupt"), std::string::npos) << err;
  expect_same_jets(*cold, *rebuilt);
  EXPECT_EQ(hit(*fresh(4)), JitCacheHit::Disk);
}

TEST_F(BatchCache, CachedSaysWhatARequestWouldFind) {
  EXPECT_FALSE(batch_kernel_cached(model_, 4, opts_));
  fresh(4);
  EXPECT_TRUE(batch_kernel_cached(model_, 4, opts_));  // memory
  clear_batch_jit_memory_cache();
  EXPECT_TRUE(batch_kernel_cached(model_, 4, opts_));  // disk
  EXPECT_FALSE(batch_kernel_cached(model_, 2, opts_));
  JitOptions no_disk = opts_;
  no_disk.use_disk_cache = false;
  EXPECT_FALSE(batch_kernel_cached(model_, 4, no_disk));
}

TEST_F(BatchCache, DisabledDiskCacheWritesNothing) {
  JitOptions no_disk = opts_;
  no_disk.use_disk_cache = false;
  fs::create_directories(dir_);
  const auto k = jit_compile_batch(model_, 4, no_disk);
  EXPECT_EQ(hit(*k), JitCacheHit::None);
  EXPECT_TRUE(batch_entries().empty());
}

}  // namespace
}  // namespace taylorc

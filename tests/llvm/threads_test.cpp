// One JIT kernel used from several threads at once (an ensemble), and
// concurrent compilation requests for one model (compiled once).
#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include "compiler/backend/llvm/kernel_cache.hpp"
#include "compiler/check/load.hpp"
#include "jit_test_support.hpp"

namespace taylorc {
namespace {

constexpr int kThreads = 4;

TEST(JitThreads, OneKernelFromFourThreadsGivesIdenticalResults) {
  const model::Model m = load_model_file(test::model_path("functions"));
  for (JitShape shape : {JitShape::Unrolled, JitShape::Compact}) {
    JitCompiler compiler;
    const auto kernel = compiler.get<double>(m, test::memory_only(shape, 18));
    // Each thread integrates its own initial time; results are compared with
    // the same computation done alone.
    auto run = [&](int thread, std::vector<double>& out) {
      for (int rep = 0; rep < 200; ++rep) out = test::tape_of<double>(*kernel, 18, 0.01 * thread);
    };
    std::vector<std::vector<double>> expected(kThreads), got(kThreads);
    for (int i = 0; i < kThreads; ++i)
      expected[static_cast<std::size_t>(i)] = test::tape_of<double>(*kernel, 18, 0.01 * i);
    std::vector<std::thread> threads;
    for (int i = 0; i < kThreads; ++i) threads.emplace_back(run, i, std::ref(got[static_cast<std::size_t>(i)]));
    for (auto& t : threads) t.join();
    for (int i = 0; i < kThreads; ++i)
      EXPECT_EQ(got[static_cast<std::size_t>(i)], expected[static_cast<std::size_t>(i)]);
  }
}

TEST(JitThreads, ConcurrentRequestsCompileOnce) {
  const model::Model m = load_model_file(test::model_path("kepler"));
  JitCompiler compiler;
  std::vector<std::shared_ptr<const JitKernel<double>>> kernels(kThreads);
  std::vector<std::thread> threads;
  for (int i = 0; i < kThreads; ++i)
    threads.emplace_back([&, i] {
      kernels[static_cast<std::size_t>(i)] = compiler.get<double>(m, test::memory_only(JitShape::Compact, 0));
    });
  for (auto& t : threads) t.join();
  int cold = 0;
  for (const auto& k : kernels) cold += k->stats().cache == JitCacheHit::None ? 1 : 0;
  EXPECT_EQ(cold, 1);
  EXPECT_EQ(compiler.size(), 1u);
  const auto reference = test::tape_of<double>(*kernels[0], 10);
  for (const auto& k : kernels) EXPECT_EQ(test::tape_of<double>(*k, 10), reference);
}

}  // namespace
}  // namespace taylorc

#include "compiler/backend/llvm/batch_jit.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <future>
#include <mutex>
#include <string>
#include <unordered_map>

#include <llvm/Support/SHA256.h>

#include "compiler/backend/kernel_info.hpp"
#include "compiler/backend/llvm/batch_emitter.hpp"
#include "compiler/backend/llvm/batch_unrolled.hpp"
#include "compiler/backend/llvm/cache_key.hpp"
#include "compiler/backend/llvm/codegen.hpp"
#include "compiler/backend/llvm/disk_cache.hpp"
#include "compiler/backend/llvm/host_target.hpp"
#include "compiler/backend/llvm/jit.hpp"
#include "compiler/backend/llvm/jit_api.hpp"
#include "compiler/backend/llvm/model_inputs.hpp"
#include "compiler/backend/llvm/optimizer.hpp"
#include "compiler/source/diagnostic.hpp"

namespace taylorc {

namespace {

using namespace llvm_backend;

using JetFn = void (*)(double*, int, const BatchInputs<double>*);

// Linked batch code, shared by every kernel of one key in the process.
struct BatchCode {
  std::unique_ptr<LinkedObject> object;
  JetFn jet = nullptr;
  int order = -1;  // Unrolled: the only order `jet` computes
  std::size_t object_bytes = 0;
};
using BatchCodePtr = std::shared_ptr<const BatchCode>;

// The compact batch kernel an unrolled one runs for its other orders, built
// on the first such call (a campaign never asks for another order).
class LazyCompactBatch {
 public:
  LazyCompactBatch(model::Model m, int width, JitOptions opts)
      : model_(std::move(m)), width_(width), opts_(std::move(opts)) {
    opts_.shape = JitShape::Compact;
  }
  const BatchKernel<double>& get() const {
    std::call_once(once_, [&] { kernel_ = jit_compile_batch(model_, width_, opts_); });
    return *kernel_;
  }

 private:
  model::Model model_;
  int width_;
  JitOptions opts_;
  mutable std::once_flag once_;
  mutable std::shared_ptr<const BatchKernel<double>> kernel_;
};

class JitBatchKernel final : public BatchKernel<double> {
 public:
  JitBatchKernel(BatchCodePtr code, std::shared_ptr<const Kernel<double>> scalar, BatchJitStats stats,
                 std::shared_ptr<LazyCompactBatch> other_orders)
      : code_(std::move(code)), scalar_(std::move(scalar)), stats_(stats), other_orders_(std::move(other_orders)) {}

  const KernelInfo& info() const override { return scalar_->info(); }
  int width() const override { return stats_.width; }
  void jet(double* tape, int order, const BatchInputs<double>& in) const override {
    if (order < 0) throw std::invalid_argument("taylorc: jet order must be >= 0, got " + std::to_string(order));
    if (code_->order >= 0 && order != code_->order) return other_orders_->get().jet(tape, order, in);
    code_->jet(tape, order, &in);
  }
  const Kernel<double>& scalar() const override { return *scalar_; }
  const BatchJitStats& stats() const { return stats_; }

 private:
  BatchCodePtr code_;
  std::shared_ptr<const Kernel<double>> scalar_;
  BatchJitStats stats_;
  std::shared_ptr<LazyCompactBatch> other_orders_;  // Unrolled: the compact code for the other orders
};

std::string shape_text(const BatchSpec& spec) {
  if (spec.shape == JitShape::Compact) return "compact (cheap rows inline, up to 4 rows per call) order any";
  return "unrolled order " + std::to_string(spec.order) + (spec.quick_codegen ? " quick" : " o3");
}

// Everything that changes the batch code: the dynamics (the only
// decomposition the batch jet runs), the lane width, the input counts, the
// shape (compact, any order: the order is a runtime argument; or unrolled at
// one order; always exact) and what the scalar key has of the host and the
// code format.
CacheKey batch_cache_key(const LoweredModel& lowered, int width, const BatchSpec& spec, const InputCounts& counts) {
  const std::string text = "taylorc jit batch code v" + std::to_string(kCodeFormatVersion) + "\n" +
                           host_target().description() + "\nwidth " + std::to_string(width) + " shape " +
                           shape_text(spec) + " exact\ninputs " + std::to_string(counts.n_params) + " " +
                           std::to_string(counts.n_modes) + " " + std::to_string(counts.n_tables) + " " +
                           std::to_string(counts.n_piecewise) + "\n[dynamics]\n" + canonical_text(lowered.dynamics);
  CacheKey key;
  key.digest =
      llvm::SHA256::hash(llvm::ArrayRef<std::uint8_t>(reinterpret_cast<const std::uint8_t*>(text.data()), text.size()));
  return key;
}

std::string entry_name(const model::Model& m, int width, const BatchSpec& spec) {
  return m.name + "_batch" + std::to_string(width) +
         (spec.shape == JitShape::Unrolled ? "_k" + std::to_string(spec.order) : std::string());
}

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

DiskEntry compile_batch_object(const model::Model& m, const LoweredModel& lowered, int width, const BatchSpec& spec) {
  llvm::LLVMContext ctx;
  auto tm = create_host_machine();
  auto module = std::make_unique<llvm::Module>(entry_name(m, width, spec), ctx);
  module->setTargetTriple(tm->getTargetTriple().str());
  module->setDataLayout(tm->createDataLayout());
  if (spec.shape == JitShape::Unrolled) {
    check_inputs(lowered.dynamics, input_counts(m));
    emit_unrolled_batch_jet(*module, lowered.dynamics, width, input_counts(m), spec.order, kBatchJetSymbol);
  } else {
    emit_batch_jet(*module, lowered.dynamics, width, input_counts(m));
  }
  verify_module(*module);
  optimise_module(*module, *tm, false, spec.quick_codegen);
  // As the scalar unrolled code (object_compiler.cpp): FastISel for big
  // straight-line code.
  if (spec.quick_codegen) tm->setFastISel(true);
  DiskEntry entry;
  entry.ir_instructions = count_instructions(*module);
  entry.object = emit_object(*module, *tm);
  return entry;
}

BatchCodePtr link_batch(const DiskEntry& entry, const std::string& name, int order, BatchJitStats& stats) {
  const auto t0 = std::chrono::steady_clock::now();
  auto code = std::make_shared<BatchCode>();
  code->object = LinkedObject::link(entry.object, name);
  code->jet = reinterpret_cast<JetFn>(code->object->address(kBatchJetSymbol));
  code->object_bytes = entry.object.size();
  code->order = order;
  stats.link_ms = ms_since(t0);
  return code;
}

// Disk, then a cold compilation (stored back to disk), as the scalar JIT.
BatchCodePtr build(const model::Model& m, const LoweredModel& lowered, int width, const BatchSpec& spec,
                   const CacheKey& key, const JitOptions& opts, BatchJitStats& stats) {
  const std::string name = entry_name(m, width, spec);
  const std::optional<DiskCache> disk = DiskCache::open(opts);
  if (disk) {
    if (auto entry = disk->load(key, name)) {
      try {
        BatchCodePtr code = link_batch(*entry, name, spec.order, stats);
        stats.cache = JitCacheHit::Disk;
        return code;
      } catch (const CompileError& e) {  // checksummed but unloadable: treat as corrupt
        DiskCache::warn_corrupt(disk->entry_path(key, name), e.what());
      }
    }
  }
  const DiskEntry entry = compile_batch_object(m, lowered, width, spec);
  BatchCodePtr code = link_batch(entry, name, spec.order, stats);
  if (disk) disk->store(key, name, entry);
  return code;
}

struct MemoryCache {
  std::mutex mutex;
  std::unordered_map<std::string, std::shared_future<BatchCodePtr>> entries;

  static MemoryCache& global() {
    static MemoryCache instance;
    return instance;
  }
  bool contains(const std::string& id) {
    std::lock_guard lock(mutex);
    return entries.count(id) != 0;
  }
};

int checked_width(int width) {
  if (width == 0) width = host_batch_width();
  if (width < 1 || width > 8) throw CompileError("taylorc: batch width must be 1 to 8, not " + std::to_string(width));
  return width;
}

}  // namespace

int host_batch_width() {
  const auto& f = host_target().features;
  auto has = [&](const char* name) { return std::find(f.begin(), f.end(), name) != f.end(); };
  if (has("+avx512f")) return 8;
  if (has("+avx")) return 4;
  return 2;
}

std::shared_ptr<const BatchKernel<double>> jit_compile_batch(const model::Model& m, int width, const JitOptions& opts) {
  const auto t0 = std::chrono::steady_clock::now();
  width = checked_width(width);
  std::shared_ptr<const Kernel<double>> scalar = jit_compile(m, opts);
  const LoweredModel lowered = lower_for_jit(m);
  const BatchSpec spec = resolve_batch_spec(lowered.dynamics, opts, width);
  const CacheKey key = batch_cache_key(lowered, width, spec, input_counts(m));
  const std::string id = key.hex();

  BatchJitStats stats;
  stats.width = width;
  stats.shape = spec.shape;
  stats.order = spec.order;
  MemoryCache& memory = MemoryCache::global();
  std::promise<BatchCodePtr> promise;
  std::shared_future<BatchCodePtr> future;
  bool owner = false;
  {
    std::lock_guard lock(memory.mutex);
    if (auto it = memory.entries.find(id); it != memory.entries.end()) {
      future = it->second;
    } else {
      owner = true;
      future = promise.get_future().share();
      memory.entries.emplace(id, future);
    }
  }
  BatchCodePtr code;
  if (owner) {
    try {
      code = build(m, lowered, width, spec, key, opts, stats);
      promise.set_value(code);
    } catch (...) {
      promise.set_exception(std::current_exception());
      std::lock_guard lock(memory.mutex);
      memory.entries.erase(id);  // a later request tries again
      throw;
    }
  } else {
    code = future.get();  // rethrows the owner's failure
    stats.cache = JitCacheHit::Memory;
  }
  stats.object_bytes = code->object_bytes;
  stats.compile_ms = ms_since(t0);
  if (opts.verbose)
    std::fprintf(stderr, "taylorc: jit %s: batch W=%d, %s, %zu-byte object, %.2f ms (cache: %s; link %.2f ms)\n",
                 m.name.c_str(), width, shape_text(spec).c_str(), stats.object_bytes, stats.compile_ms,
                 to_string(stats.cache), stats.link_ms);
  std::shared_ptr<LazyCompactBatch> other_orders;
  if (spec.shape == JitShape::Unrolled) other_orders = std::make_shared<LazyCompactBatch>(m, width, opts);
  return std::make_shared<JitBatchKernel>(std::move(code), std::move(scalar), stats, std::move(other_orders));
}

const BatchJitStats* batch_jit_stats(const BatchKernel<double>& k) {
  const auto* j = dynamic_cast<const JitBatchKernel*>(&k);
  return j ? &j->stats() : nullptr;
}

JitShape batch_jit_shape(const model::Model& m, int width, const JitOptions& opts) {
  return resolve_batch_spec(lower_for_jit(m).dynamics, opts, checked_width(width)).shape;
}

bool batch_kernel_cached(const model::Model& m, int width, const JitOptions& opts) {
  width = checked_width(width);
  const LoweredModel lowered = lower_for_jit(m);
  const BatchSpec spec = resolve_batch_spec(lowered.dynamics, opts, width);
  const CacheKey key = batch_cache_key(lowered, width, spec, input_counts(m));
  if (MemoryCache::global().contains(key.hex())) return true;
  const std::optional<std::filesystem::path> dir = DiskCache::directory_for(opts);
  if (!dir) return false;
  std::error_code ec;
  // The entry's name, without opening (and so trusting) the directory: a
  // look-up, not a load; jit_compile_batch checks it as any entry.
  return std::filesystem::exists(DiskCache(*dir, 0).entry_path(key, entry_name(m, width, spec)), ec);
}

void clear_batch_jit_memory_cache() {
  MemoryCache& memory = MemoryCache::global();
  std::lock_guard lock(memory.mutex);
  memory.entries.clear();
}

}  // namespace taylorc

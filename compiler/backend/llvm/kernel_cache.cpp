#include "compiler/backend/llvm/kernel_cache.hpp"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <future>
#include <mutex>
#include <stdexcept>
#include <unordered_map>

#include "compiler/backend/kernel_info.hpp"
#include "compiler/backend/llvm/cache_key.hpp"
#include "compiler/backend/llvm/disk_cache.hpp"
#include "compiler/backend/llvm/host_target.hpp"
#include "compiler/backend/llvm/jit.hpp"
#include "compiler/backend/llvm/model_inputs.hpp"
#include "compiler/backend/llvm/object_compiler.hpp"
#include "compiler/source/diagnostic.hpp"

namespace taylorc {

using namespace llvm_backend;

namespace {

using CodePtr = std::shared_ptr<const CompiledCode>;

CodePtr build(const LoweredModel& lowered, const ModuleSpec& spec, const CacheKey& key, const JitOptions& opts,
              JitStats& stats);
void report(const std::string& model, const JitStats& s);

// The compact code for an unrolled kernel's other orders, built when first
// asked for: from the disk cache (the entry an explicit Compact request
// writes too) or compiled. The closure keeps its own copy of the model.
std::shared_ptr<LazyCode> lazy_fallback(const LoweredModel& lowered, const ModuleSpec& unrolled,
                                        const JitOptions& opts) {
  ModuleSpec compact = unrolled;
  compact.shape = JitShape::Compact;
  compact.order = -1;
  compact.compact_fallback = false;
  compact.quick_codegen = false;
  auto model = std::make_shared<const LoweredModel>(lowered);
  return std::make_shared<LazyCode>([model, compact, opts] {
    const auto t0 = std::chrono::steady_clock::now();
    JitStats stats;
    CodePtr code = build(*model, compact, make_cache_key(*model, compact, host_target().description()), opts, stats);
    stats.ir_instructions = code->ir_instructions;
    stats.object_bytes = code->object_bytes;
    stats.compile_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    if (opts.verbose) report(model->dynamics.model_name + " (fallback for other orders)", stats);
    return code;
  });
}

CodePtr link_code(const DiskEntry& entry, const LoweredModel& lowered, const ModuleSpec& spec, const JitOptions& opts) {
  const std::string& name = lowered.dynamics.model_name;
  CompiledCode code;
  code.object = LinkedObject::link(entry.object, name);
  auto fn = [&](const char* symbol) { return reinterpret_cast<void*>(code.object->address(symbol)); };
  code.jet = fn(kJetSymbol);
  if (spec.shape == JitShape::Unrolled) {
    code.jet_order0 = fn(kJetOrderZeroSymbol);
    if (spec.compact_fallback) code.fallback = lazy_fallback(lowered, spec, opts);
  }
  code.initial_state = fn(kInitialStateSymbol);
  code.action_values = fn(kActionValuesSymbol);
  code.shape = spec.shape;
  code.order = spec.order;
  code.ir_instructions = entry.ir_instructions;
  code.object_bytes = entry.object.size();
  return std::make_shared<const CompiledCode>(std::move(code));
}

// Auto chooses Compact for models whose unrolled code is expensive to
// compile (resolve_spec); but when that unrolled code is already in the disk
// cache (an earlier `--shape unrolled` run, or JitOptions::shape = Unrolled,
// compiled it), loading it costs milliseconds and the faster shape wins.
ModuleSpec prefer_cached_unrolled(const LoweredModel& lowered, const ModuleSpec& spec, const JitOptions& opts,
                                  ScalarType scalar, const InputCounts& counts) {
  if (opts.shape != JitShape::Auto || spec.shape != JitShape::Compact || opts.order < 1) return spec;
  // Only a trusted, usable cache counts (open() checks it, warning once).
  const std::optional<DiskCache> disk = DiskCache::open(opts);
  if (!disk) return spec;
  JitOptions unrolled_opts = opts;
  unrolled_opts.shape = JitShape::Unrolled;
  ModuleSpec unrolled;
  try {
    unrolled = resolve_spec(lowered.dynamics, unrolled_opts, scalar, counts);
  } catch (const CompileError&) {
    return spec;  // too big to unroll at all
  }
  const CacheKey key = make_cache_key(lowered, unrolled, host_target().description());
  std::error_code ec;
  return std::filesystem::exists(disk->entry_path(key, lowered.dynamics.model_name), ec) ? unrolled : spec;
}

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// Disk, then a cold compilation (stored back to disk).
CodePtr build(const LoweredModel& lowered, const ModuleSpec& spec, const CacheKey& key, const JitOptions& opts,
              JitStats& stats) {
  const std::string& name = lowered.dynamics.model_name;
  const std::optional<DiskCache> disk = DiskCache::open(opts);
  if (disk) {
    if (auto entry = disk->load(key, name)) {
      const auto t0 = std::chrono::steady_clock::now();
      try {
        CodePtr code = link_code(*entry, lowered, spec, opts);
        stats.link_ms = ms_since(t0);
        stats.cache = JitCacheHit::Disk;
        return code;
      } catch (const CompileError& e) {  // checksummed but unloadable: treat as corrupt
        DiskCache::warn_corrupt(disk->entry_path(key, name), e.what());
      }
    }
  }
  DiskEntry entry = compile_object(lowered, spec, stats);
  const auto t0 = std::chrono::steady_clock::now();
  CodePtr code = link_code(entry, lowered, spec, opts);
  stats.link_ms = ms_since(t0);
  if (disk) disk->store(key, name, entry);
  return code;
}

void report(const std::string& model, const JitStats& s) {
  const std::string shape =
      std::string(to_string(s.shape)) + (s.shape == JitShape::Unrolled ? " order " + std::to_string(s.order) : "");
  std::fprintf(stderr,
               "taylorc: jit %s: %s, %zu IR instructions, %zu-byte object, %.2f ms (cache: %s; emit %.2f, "
               "optimise %.2f, codegen %.2f, link %.2f ms)\n",
               model.c_str(), shape.c_str(), s.ir_instructions, s.object_bytes, s.compile_ms, to_string(s.cache),
               s.emit_ms, s.optimise_ms, s.codegen_ms, s.link_ms);
}

}  // namespace

struct JitCompiler::Impl {
  mutable std::mutex mutex;
  std::unordered_map<std::string, std::shared_future<CodePtr>> entries;
};

JitCompiler::JitCompiler() : impl_(std::make_unique<Impl>()) {}
JitCompiler::~JitCompiler() = default;

JitCompiler& JitCompiler::global() {
  static JitCompiler instance;
  return instance;
}

template <class T>
std::shared_ptr<const JitKernel<T>> JitCompiler::get(const model::Model& m, const JitOptions& opts) {
  const auto t0 = std::chrono::steady_clock::now();
  const LoweredModel lowered = lower_for_jit(m);
  KernelInfo info = make_kernel_info(m, lowered.dynamics);
  const ModuleSpec spec =
      prefer_cached_unrolled(lowered, resolve_spec(lowered.dynamics, opts, scalar_type_of<T>(), input_counts(m)), opts,
                             scalar_type_of<T>(), input_counts(m));
  const CacheKey key = make_cache_key(lowered, spec, host_target().description());
  const std::string id = key.hex();

  JitStats stats;
  stats.shape = spec.shape;
  stats.order = spec.order;
  std::promise<CodePtr> promise;
  std::shared_future<CodePtr> future;
  bool owner = false;
  {
    std::lock_guard lock(impl_->mutex);
    if (auto it = impl_->entries.find(id); it != impl_->entries.end()) {
      future = it->second;
    } else {
      owner = true;
      future = promise.get_future().share();
      impl_->entries.emplace(id, future);
    }
  }
  CodePtr code;
  if (owner) {
    try {
      code = build(lowered, spec, key, opts, stats);
      promise.set_value(code);
    } catch (...) {
      promise.set_exception(std::current_exception());
      std::lock_guard lock(impl_->mutex);
      impl_->entries.erase(id);  // a later request tries again
      throw;
    }
  } else {
    code = future.get();  // rethrows the owner's failure
    stats.cache = JitCacheHit::Memory;
  }
  stats.ir_instructions = code->ir_instructions;
  stats.object_bytes = code->object_bytes;
  stats.compile_ms = ms_since(t0);
  if (opts.verbose) report(m.name, stats);
  return std::make_shared<const JitKernel<T>>(std::move(code), std::move(info), stats);
}

void JitCompiler::clear() {
  std::lock_guard lock(impl_->mutex);
  impl_->entries.clear();
}

std::size_t JitCompiler::size() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->entries.size();
}

template std::shared_ptr<const JitKernel<double>> JitCompiler::get<double>(const model::Model&, const JitOptions&);
template std::shared_ptr<const JitKernel<long double>> JitCompiler::get<long double>(const model::Model&,
                                                                                     const JitOptions&);

}  // namespace taylorc

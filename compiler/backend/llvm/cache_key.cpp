#include "compiler/backend/llvm/cache_key.hpp"

#include <bit>
#include <cstdio>

#include <llvm/Support/SHA256.h>

#include "compiler/backend/llvm/ir_emitter.hpp"

namespace taylorc::llvm_backend {

namespace {

std::string bits(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(std::bit_cast<std::uint64_t>(v)));
  return buf;
}

std::string ints(const std::vector<int>& v) {
  std::string s;
  for (int x : v) {
    s += ' ';
    s += std::to_string(x);
  }
  return s;
}

}  // namespace

std::string CacheKey::hex() const {
  static const char* digits = "0123456789abcdef";
  std::string s;
  for (std::uint8_t b : digest) {
    s += digits[b >> 4];
    s += digits[b & 15];
  }
  return s;
}

std::string canonical_text(const Decomposition& d) {
  std::string s = "states " + std::to_string(d.n_states) + "\n";
  for (const AuxVar& a : d.aux) {
    s += "op " + std::to_string(static_cast<int>(a.op)) + " args" + ints(a.args) + " scalar " +
         std::to_string(static_cast<int>(a.scalar.kind)) + " " + bits(a.scalar.value) + " " +
         std::to_string(a.scalar.index) + (a.scalar.reciprocal ? " reciprocal" : "") + " exp " + bits(a.exponent) +
         " partner " + std::to_string(a.partner) + " index " + std::to_string(a.index) + " guard " +
         std::to_string(a.guard) + " " + std::to_string(a.guard_branch);
    for (const LinTerm& t : a.terms)
      s += " term " + std::to_string(t.var) + (t.negate ? " -" : " +") + (t.scaled ? " scaled " : " ") +
           std::to_string(static_cast<int>(t.scalar.kind)) + " " + bits(t.scalar.value) + " " +
           std::to_string(t.scalar.index) + (t.scalar.reciprocal ? " reciprocal" : "");
    s += "\n";
  }
  s += "step rows " + std::to_string(d.n_step_vars) + "\n";
  s += "der" + ints(d.der_var) + "\noutputs" + ints(d.output_var) + "\nevents" + ints(d.event_var) + "\n";
  return s;
}

CacheKey make_cache_key(const LoweredModel& lowered, const ModuleSpec& spec, const std::string& host_description) {
  std::string text = "taylorc jit code v" + std::to_string(kCodeFormatVersion) + "\n" + host_description + "\n";
  text += "scalar " + std::to_string(static_cast<int>(spec.config.scalar)) + " shape " +
          std::to_string(static_cast<int>(spec.shape)) + " order " + std::to_string(spec.order) + " fallback " +
          std::to_string(spec.compact_fallback) + " contract " + std::to_string(spec.config.fp_contract) + " fast " +
          std::to_string(spec.config.fast_math) + " fused " + std::to_string(spec.config.fused_multiply_add) +
          " quick " + std::to_string(spec.quick_codegen) + "\n";
  text += "inputs " + std::to_string(spec.counts.n_params) + " " + std::to_string(spec.counts.n_modes) + " " +
          std::to_string(spec.counts.n_tables) + " " + std::to_string(spec.counts.n_piecewise) + "\n";
  text += "[dynamics]\n" + canonical_text(lowered.dynamics) + "[initial]\n" + canonical_text(lowered.initial) +
          "[actions]\n" + canonical_text(lowered.actions);
  CacheKey key;
  key.digest =
      llvm::SHA256::hash(llvm::ArrayRef<std::uint8_t>(reinterpret_cast<const std::uint8_t*>(text.data()), text.size()));
  return key;
}

}  // namespace taylorc::llvm_backend

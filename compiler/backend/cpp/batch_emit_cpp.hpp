// The C++ backend's batch kernels (issue 12, lane ABI of
// runtime/kernel/batch_kernel.hpp): the loop form of the scalar kernel
// (emit_cpp.hpp) printed on VecLanes<W> (runtime/kernel/simd_lanes.hpp,
// GCC/Clang vector extensions), one jet per requested width W.
//
// Every row is the scalar loop form's statement, the same text
// (cpp_row_statement) with T = VecLanes<W> and the inputs read lane-wise, so
// lane j computes the scalar kernel's operations in the scalar order: bit
// for bit the batch interpreter's and the scalar kernels' numbers. A loop
// over the order (no straight-line code): the build time of a batch kernel is
// that of one more loop-form instantiation per width.
//
// Per-lane piecewise branches as the JIT's batch kernels do it: a Select row
// blends its branches' coefficients lane by lane (a vector compare and a
// select, no control flow); a row guarded by one branch is computed in every
// lane when some lane is in that branch, skipped when none is.
#pragma once

#include <string>
#include <vector>

#include "compiler/decompose/decomposition.hpp"

namespace taylorc {

struct BatchCppSource {
  std::string header;  // <stem>_batch.hpp: make_batch_kernel(width), batch_widths
  std::string source;  // <stem>_batch.cpp: the jets, one instantiation per width
};

// `header_name`: the scalar kernel's header (<stem>.hpp, emit_cpp), which
// the source includes; `batch_header_name` the batch header's name. widths:
// each of 1, 2, 4, 8 (std::invalid_argument otherwise, or if empty).
BatchCppSource emit_batch_cpp(const model::Model& m, const LoweredModel& lowered, const std::string& origin,
                              const std::string& header_name, const std::string& batch_header_name,
                              const std::vector<int>& widths);

}  // namespace taylorc

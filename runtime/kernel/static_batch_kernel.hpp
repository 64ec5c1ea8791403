// Adapts a generated C++ batch jet (compiler/backend/cpp/batch_emit_cpp.hpp)
// to the BatchKernel interface: one virtual call per batch jet, none inside;
// the scalar kernel is the generated model's own (StaticKernel).
#pragma once

#include "runtime/kernel/batch_kernel.hpp"
#include "runtime/kernel/simd_lanes.hpp"
#include "runtime/kernel/static_kernel.hpp"

namespace taylorc {

// A batch's inputs as the generated statements read them: the scalar
// kernel's statement text (`in.t`, `in.params[i]`, `in.modes[i]`,
// `in.table_segments[i]`) then yields each lane's own value in its lane.
template <int W>
struct BatchView {
  explicit BatchView(const BatchInputs<double>& b)
      : t(VecLanes<W>::load(b.t)),
        params{b.params},
        modes{b.modes},
        table_segments{b.table_segments},
        branches(b.branches),
        skip_outputs(b.skip_outputs != 0) {}
  VecLanes<W> t;
  LaneInputArray<W> params, modes, table_segments;
  const std::int32_t* branches;  // branches[b * W + j]
  bool skip_outputs;
};

// Model: the generated scalar model (Model::info, jet, ...); Jet: the
// generated batch jet at width W, `void(double*, int, const BatchInputs<double>&)`.
template <class Model, int W, void (*Jet)(double*, int, const BatchInputs<double>&)>
class StaticBatchKernel final : public BatchKernel<double> {
 public:
  const KernelInfo& info() const override { return Model::info(); }
  int width() const override { return W; }
  void jet(double* tape, int order, const BatchInputs<double>& in) const override { Jet(tape, order, in); }
  const Kernel<double>& scalar() const override { return scalar_; }

 private:
  StaticKernel<Model, double> scalar_;
};

}  // namespace taylorc

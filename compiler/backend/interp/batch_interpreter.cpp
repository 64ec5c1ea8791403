#include "compiler/backend/interp/batch_interpreter.hpp"

#include <stdexcept>
#include <string>

#include "compiler/backend/interp/coefficient.hpp"
#include "runtime/kernel/lanes.hpp"

namespace taylorc {

namespace {

// The batch interpreter's inputs (see coefficient.hpp): lane j of every
// input, lane-minor (batch_kernel.hpp).
template <class T, int W>
struct LaneEnv {
  using L = Lanes<T, W>;
  const BatchInputs<T>& in;

  static L gather(const T* p, int index) {
    L r;
    for (int j = 0; j < W; ++j) r.v[j] = p[index * W + j];
    return r;
  }
  L time() const { return gather(in.t, 0); }
  L scalar(const Scalar& s) const {
    switch (s.kind) {
      case Scalar::Kind::Const: return L(s.reciprocal ? T(1) / T(s.value) : T(s.value));
      case Scalar::Kind::Param: return gather(in.params, s.index);
      case Scalar::Kind::Mode: return gather(in.modes, s.index);
      case Scalar::Kind::TableSegment: return gather(in.table_segments, s.index);
    }
    return L(0);
  }
  // A guarded row is computed (in every lane) when any lane needs it.
  bool active(int guard, int branch) const {
    for (int j = 0; j < W; ++j)
      if (in.branches[guard * W + j] == branch) return true;
    return false;
  }
  template <class Row>
  void select(const AuxVar& a, int k, L* w, Row&& row) const {
    for (int j = 0; j < W; ++j) w[k].v[j] = row(a.args[static_cast<std::size_t>(in.branches[a.index * W + j])])[k].v[j];
  }
};

template <class T, int W>
void run_lanes(const Decomposition& d, T* tape, int order, const BatchInputs<T>& in) {
  // The tape is an array of Lanes<T, W> (same layout, see lanes.hpp).
  auto* lanes = reinterpret_cast<Lanes<T, W>*>(tape);
  interp::run_jet(d, lanes, order, LaneEnv<T, W>{in}, in.skip_outputs != 0);
}

}  // namespace

template <class T>
void interpret_batch_jet(const Decomposition& d, int width, T* tape, int order, const BatchInputs<T>& in) {
  switch (width) {
    case 1: return run_lanes<T, 1>(d, tape, order, in);
    case 2: return run_lanes<T, 2>(d, tape, order, in);
    case 3: return run_lanes<T, 3>(d, tape, order, in);
    case 4: return run_lanes<T, 4>(d, tape, order, in);
    case 5: return run_lanes<T, 5>(d, tape, order, in);
    case 6: return run_lanes<T, 6>(d, tape, order, in);
    case 7: return run_lanes<T, 7>(d, tape, order, in);
    case 8: return run_lanes<T, 8>(d, tape, order, in);
    default: throw std::invalid_argument("batch width must be 1 to 8, not " + std::to_string(width));
  }
}

template <class T>
InterpretedBatchKernel<T>::InterpretedBatchKernel(std::shared_ptr<const InterpretedKernel<T>> scalar, int width)
    : scalar_(std::move(scalar)), width_(width) {
  if (width < 1 || width > kMaxBatchWidth)
    throw std::invalid_argument("batch width must be 1 to 8, not " + std::to_string(width));
}

template <class T>
void InterpretedBatchKernel<T>::jet(T* tape, int order, const BatchInputs<T>& in) const {
  interpret_batch_jet(scalar_->lowered().dynamics, width_, tape, order, in);
}

template <class T>
std::unique_ptr<InterpretedBatchKernel<T>> make_batch_interpreter(const model::Model& m, int width) {
  std::shared_ptr<const InterpretedKernel<T>> scalar = make_interpreter<T>(m);
  return std::make_unique<InterpretedBatchKernel<T>>(std::move(scalar), width);
}

template void interpret_batch_jet<double>(const Decomposition&, int, double*, int, const BatchInputs<double>&);
template class InterpretedBatchKernel<double>;
template std::unique_ptr<InterpretedBatchKernel<double>> make_batch_interpreter<double>(const model::Model&, int);

}  // namespace taylorc

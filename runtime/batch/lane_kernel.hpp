// A lane of a batch as a scalar Kernel<T>: each lane's TaylorIntegrator
// calls it as it would any kernel, and it hands back the lane's slice of the
// batch jet the BatchTaylorIntegrator computed for all lanes at once: the
// rows a step reads (states, event functions, the arguments of piecewise
// definitions and tables) and those the caller names (read_rows), a few of
// the model's hundreds for HORUS; the other rows of the lane's tape are not
// written (as the output rows a skip_outputs jet leaves).
//
// It does so only when the call's inputs are exactly those the batch was
// computed for (state, time, parameters, modes, branches, segments: compared
// bit for bit); any other call -- a jet recomputed after a branch switch,
// outputs -- goes to the scalar kernel. The batch kernel's contract (lane j
// = the scalar jet, bit for bit) makes both the same numbers, so a lane
// takes exactly the scalar integrator's steps.
#pragma once

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <vector>

#include "runtime/kernel/batch_kernel.hpp"

namespace taylorc {

template <class T>
class LaneKernel final : public Kernel<T> {
 public:
  LaneKernel(const BatchKernel<T>& batch, int lane) : batch_(&batch), lane_(lane) {
    const KernelInfo& info = batch.info();
    state_.resize(static_cast<std::size_t>(info.n_states));
    params_.resize(static_cast<std::size_t>(info.n_params));
    modes_.resize(info.mode_names.size());
    branches_.resize(static_cast<std::size_t>(info.n_piecewise));
    segments_.resize(info.tables.size() * kTableSegmentStride);
    std::vector<int> rows;
    for (int i = 0; i < info.n_states; ++i) rows.push_back(i);
    for (const EventInfo& e : info.events) {
      rows.push_back(e.var);
      rows.insert(rows.end(), e.scale_vars.begin(), e.scale_vars.end());
    }
    for (const PiecewiseInfo& p : info.piecewise) rows.push_back(p.arg_var);
    for (const TableInfo& t : info.tables) rows.push_back(t.arg_var);
    read_rows(rows);
  }

  // Rows of the lane's tape the caller reads too (say, an output among the
  // step rows, TaylorIntegrator::tape()); rows outside [0, n_step_vars)
  // are never computed for a step and are ignored.
  void read_rows(const std::vector<int>& rows) {
    for (int v : rows)
      if (v >= 0 && v < batch_->info().n_step_vars) rows_.push_back(v);
    std::sort(rows_.begin(), rows_.end());
    rows_.erase(std::unique(rows_.begin(), rows_.end()), rows_.end());
    // Runs of consecutive rows (the states, most event functions): one copy each.
    runs_.clear();
    for (std::size_t i = 0; i < rows_.size(); ++i)
      if (i > 0 && rows_[i] == rows_[i - 1] + 1) ++runs_.back().count;
      else runs_.push_back({rows_[i], i, 1});
  }

  const KernelInfo& info() const override { return batch_->info(); }
  void initial_state(const T* params, T* x) const override { batch_->scalar().initial_state(params, x); }
  void action_values(const T* x, const StepInputs<T>& in, T* out) const override {
    batch_->scalar().action_values(x, in, out);
  }

  // Records the inputs of this lane's next jet (the batch tape's lane is
  // filled from them), from the integrator's state and step_inputs().
  void expect(const T* x, const StepInputs<T>& in) {
    std::memcpy(state_.data(), x, state_.size() * sizeof(T));
    t_ = in.t;
    copy(params_, in.params);
    copy(modes_, in.modes);
    copy(branches_, in.branches);
    copy(segments_, in.table_segments);
    pending_ = true;
  }
  // The rows this lane reads (rows()) of the batch jet, order `order`
  // (skip_outputs set): row rows()[i], coefficient k at lane_rows[i (order + 1) + k].
  void ready(const T* lane_rows, int order) {
    lane_rows_ = lane_rows;
    order_ = order;
  }
  const std::vector<int>& rows() const { return rows_; }
  void cancel() { pending_ = false; }
  bool pending() const { return pending_; }

  void jet(T* tape, int order, const StepInputs<T>& in) const override {
    if (pending_ && lane_rows_ != nullptr && order == order_ && in.skip_outputs && matches(tape, order, in)) {
      const std::size_t n = static_cast<std::size_t>(order + 1);
      for (const Run& r : runs_)
        std::memcpy(tape + static_cast<std::size_t>(r.row) * n, lane_rows_ + r.at * n, r.count * n * sizeof(T));
      pending_ = false;
      ++served_;
      return;
    }
    ++fallbacks_;
    batch_->scalar().jet(tape, order, in);
  }

  std::int64_t served() const { return served_; }        // jets from the batch
  std::int64_t fallbacks() const { return fallbacks_; }  // scalar jets

 private:
  template <class V>
  static void copy(std::vector<V>& dst, const V* src) {
    if (!dst.empty()) std::memcpy(dst.data(), src, dst.size() * sizeof(V));
  }
  template <class V>
  static bool same(const std::vector<V>& a, const V* b) {
    return a.empty() || std::memcmp(a.data(), b, a.size() * sizeof(V)) == 0;
  }
  bool matches(const T* tape, int order, const StepInputs<T>& in) const {
    for (std::size_t i = 0; i < state_.size(); ++i)
      if (std::memcmp(&state_[i], &tape[i * static_cast<std::size_t>(order + 1)], sizeof(T)) != 0) return false;
    return std::memcmp(&t_, &in.t, sizeof(T)) == 0 && same(params_, in.params) && same(modes_, in.modes) &&
           same(branches_, in.branches) && same(segments_, in.table_segments);
  }

  const BatchKernel<T>* batch_;
  int lane_;
  std::vector<int> rows_;  // served from the batch tape, ascending
  struct Run {
    int row;            // first row
    std::size_t at;     // its index in rows_
    std::size_t count;  // consecutive rows
  };
  std::vector<Run> runs_;
  std::vector<T> state_, params_, modes_, segments_;
  std::vector<std::int32_t> branches_;
  T t_ = T(0);
  const T* lane_rows_ = nullptr;
  int order_ = -1;
  mutable bool pending_ = false;
  mutable std::int64_t served_ = 0, fallbacks_ = 0;
};

}  // namespace taylorc

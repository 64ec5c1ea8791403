#include "runtime/batch/batch_integrator.hpp"

#include "runtime/batch/lane_rows.hpp"

#include <stdexcept>
#include <utility>

namespace taylorc {

template <class T>
BatchTaylorIntegrator<T>::BatchTaylorIntegrator(const BatchKernel<T>& kernel, TaylorOptions<T> options)
    : kernel_(&kernel), options_(std::move(options)), width_(kernel.width()) {
  if (width_ < 1) throw std::invalid_argument("BatchTaylorIntegrator: batch width must be >= 1");
  const KernelInfo& info = kernel.info();
  n_states_ = info.n_states;
  // One order for the batch: the scalar integrator's choice for these
  // options (every lane makes the same; the options stay as given, an
  // automatic order also shapes the step controller).
  order_ = TaylorIntegrator<T>(kernel.scalar(), options_).order();
  lanes_.resize(static_cast<std::size_t>(width_));
  for (int j = 0; j < width_; ++j)
    lanes_[static_cast<std::size_t>(j)].kernel = std::make_unique<LaneKernel<T>>(kernel, j);
  const std::size_t w = static_cast<std::size_t>(width_);
  tape_.assign(static_cast<std::size_t>(info.n_vars) * static_cast<std::size_t>(order_ + 1) * w, T(0));
  t_.assign(w, T(0));
  params_.assign(static_cast<std::size_t>(info.n_params) * w, T(0));
  modes_.assign(info.mode_names.size() * w, T(0));
  segments_.assign(info.tables.size() * kTableSegmentStride * w, T(0));
  branches_.assign(static_cast<std::size_t>(info.n_piecewise) * w, 0);
}

template <class T>
bool BatchTaylorIntegrator<T>::refill(int j, int n, int& next, const Begin& begin, const End& end) {
  Lane& lane = lanes_[static_cast<std::size_t>(j)];
  lane.index = -1;
  while (next < n) {
    const int index = next++;
    // A fresh integrator per trajectory: exactly the scalar integrator's start.
    lane.integrator = std::make_unique<TaylorIntegrator<T>>(*lane.kernel, options_);
    ++stats_.trajectories;
    if (begin(index, j, *lane.integrator)) {
      lane.index = index;
      return true;
    }
    end(index, j, *lane.integrator);
  }
  return false;
}

template <class T>
void BatchTaylorIntegrator<T>::load(int j, const Lane& lane) {
  const TaylorIntegrator<T>& ti = *lane.integrator;
  const StepInputs<T> in = ti.step_inputs();
  lane.kernel->expect(ti.state().data(), in);
  const std::size_t w = static_cast<std::size_t>(width_), jj = static_cast<std::size_t>(j);
  for (int i = 0; i < n_states_; ++i) tape_[batch_index(i, 0, order_, width_, j)] = ti.state()[i];
  t_[jj] = in.t;
  for (std::size_t i = 0; i * w < params_.size(); ++i) params_[i * w + jj] = in.params[i];
  for (std::size_t i = 0; i * w < modes_.size(); ++i) modes_[i * w + jj] = in.modes[i];
  for (std::size_t i = 0; i * w < segments_.size(); ++i) segments_[i * w + jj] = in.table_segments[i];
  for (std::size_t i = 0; i * w < branches_.size(); ++i) branches_[i * w + jj] = in.branches[i];
}

template <class T>
void BatchTaylorIntegrator<T>::compute_jets() {
  // Idle lanes compute a copy of an active lane (finite numbers, no traps).
  int active = -1;
  for (int j = 0; j < width_; ++j)
    if (lanes_[static_cast<std::size_t>(j)].index >= 0) {
      active = j;
      load(j, lanes_[static_cast<std::size_t>(j)]);
    }
  for (int j = 0; j < width_; ++j)
    if (lanes_[static_cast<std::size_t>(j)].index < 0) {
      load(j, lanes_[static_cast<std::size_t>(active)]);
    }
  BatchInputs<T> in;
  in.t = t_.data();
  in.params = params_.empty() ? nullptr : params_.data();
  in.modes = modes_.empty() ? nullptr : modes_.data();
  in.table_segments = segments_.empty() ? nullptr : segments_.data();
  in.branches = branches_.empty() ? nullptr : branches_.data();
  in.skip_outputs = 1;
  kernel_->jet(tape_.data(), order_, in);
  ++stats_.rounds;
  // Every lane's rows at once (lane_rows.hpp); all lanes read the same rows.
  const std::vector<int>& rows = lanes_.front().kernel->rows();
  const std::size_t per_lane = rows.size() * static_cast<std::size_t>(order_ + 1);
  if (lane_rows_.size() != per_lane * lanes_.size()) lane_rows_.assign(per_lane * lanes_.size(), T(0));
  std::vector<T*>& dst = lane_row_ptrs_;
  dst.resize(lanes_.size());
  for (std::size_t j = 0; j < lanes_.size(); ++j) dst[j] = lane_rows_.data() + j * per_lane;
  split_lane_rows(tape_.data(), rows, order_, width_, dst.data());
  for (std::size_t j = 0; j < lanes_.size(); ++j) lanes_[j].kernel->ready(dst[j], order_);
}

template <class T>
void BatchTaylorIntegrator<T>::run_steps(int n, const Begin& begin, const Advance& advance, const End& end) {
  if (n < 0) throw std::invalid_argument("BatchTaylorIntegrator::run: negative trajectory count");
  int next = 0;
  for (int j = 0; j < width_; ++j) refill(j, n, next, begin, end);
  for (;;) {
    bool any = false;
    for (const Lane& lane : lanes_) any = any || lane.index >= 0;
    if (!any) break;
    compute_jets();
    for (int j = 0; j < width_; ++j) {
      Lane& lane = lanes_[static_cast<std::size_t>(j)];
      if (lane.index < 0) continue;
      const std::int64_t served = lane.kernel->served(), fallbacks = lane.kernel->fallbacks();
      const bool more = advance(lane.index, j, *lane.integrator);
      lane.kernel->cancel();  // a step that needed no jet (t_end reached) leaves it unused
      stats_.lane_steps += lane.kernel->served() - served;
      stats_.scalar_jets += lane.kernel->fallbacks() - fallbacks;
      if (more) continue;
      end(lane.index, j, *lane.integrator);
      refill(j, n, next, begin, end);
    }
  }
}

template <class T>
void BatchTaylorIntegrator<T>::run(int n, const Setup& setup, const Finish& finish) {
  std::vector<Propagation<T>> propagations(static_cast<std::size_t>(width_));
  run_steps(
      n,
      [&](int index, int lane, TaylorIntegrator<T>& ti) {
        propagations[static_cast<std::size_t>(lane)] = ti.begin_propagation(setup(index, ti));
        return true;
      },
      [&](int, int lane, TaylorIntegrator<T>& ti) {
        return ti.continue_propagation(propagations[static_cast<std::size_t>(lane)]);
      },
      [&](int index, int lane, TaylorIntegrator<T>& ti) {
        finish(index, ti, propagations[static_cast<std::size_t>(lane)].result);
      });
}

template class BatchTaylorIntegrator<double>;

}  // namespace taylorc

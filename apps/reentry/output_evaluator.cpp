#include "apps/reentry/output_evaluator.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace taylorc::reentry {

int output_index_of(const KernelInfo& info, const std::string& name) {
  for (std::size_t i = 0; i < info.output_names.size(); ++i)
    if (info.output_names[i] == name) return static_cast<int>(i);
  throw std::invalid_argument("the model has no output '" + name + "'");
}

template <class T>
OutputEvaluatorT<T>::OutputEvaluatorT(const Kernel<T>& kernel) : kernel_(&kernel) {
  const KernelInfo& info = kernel.info();
  tape_.assign(static_cast<std::size_t>(info.n_vars), T(0));
  segments_.assign(info.tables.size() * kTableSegmentStride, T(0));
  branches_.assign(static_cast<std::size_t>(info.n_piecewise), 0);
  tables_.resize(info.tables.size());
  segment_index_.assign(info.tables.size(), 0);
}

template <class T>
void OutputEvaluatorT<T>::set_tables(std::vector<std::shared_ptr<const tables::Table>> tables) {
  if (tables.size() != kernel_->info().tables.size()) throw std::invalid_argument("OutputEvaluator: table count");
  tables_ = std::move(tables);
  for (std::size_t i = 0; i < tables_.size(); ++i) {
    tables_[i]->write_segment(0, segments_.data() + i * kTableSegmentStride);
    segment_index_[i] = 0;
  }
}

template <class T>
void OutputEvaluatorT<T>::evaluate(T t, const T* x, const T* params, const T* modes) {
  const KernelInfo& info = kernel_->info();
  StepInputs<T> in;
  in.t = t;
  in.params = params;
  in.modes = modes;
  in.table_segments = segments_.empty() ? nullptr : segments_.data();
  in.branches = branches_.empty() ? nullptr : branches_.data();
  const int passes = info.n_piecewise + static_cast<int>(tables_.size()) + 2;
  for (int pass = 0; pass < passes; ++pass) {
    for (int i = 0; i < info.n_states; ++i) tape_[static_cast<std::size_t>(i)] = x[i];
    kernel_->jet(tape_.data(), 0, in);
    bool changed = false;
    for (int p = 0; p < info.n_piecewise; ++p) {
      const PiecewiseInfo& pw = info.piecewise[static_cast<std::size_t>(p)];
      const T a = tape_[static_cast<std::size_t>(pw.arg_var)];
      if (a != a) continue;  // NaN
      const auto b = static_cast<std::int32_t>(std::upper_bound(pw.breakpoints.begin(), pw.breakpoints.end(), a) -
                                               pw.breakpoints.begin());
      if (b != branches_[static_cast<std::size_t>(p)]) {
        branches_[static_cast<std::size_t>(p)] = b;
        changed = true;
      }
    }
    for (std::size_t i = 0; i < tables_.size(); ++i) {
      const T a = tape_[static_cast<std::size_t>(info.tables[i].arg_var)];
      if (a != a) continue;
      const int s = tables_[i]->segment(static_cast<double>(a));
      // segments_ holds segment_index_'s data: a pass that changes no
      // segment and no branch computed the tape from its own choices.
      if (s != segment_index_[i]) {
        segment_index_[i] = s;
        tables_[i]->write_segment(s, segments_.data() + i * kTableSegmentStride);
        changed = true;
      }
    }
    if (!changed) return;
  }
}

template <class T>
int OutputEvaluatorT<T>::output_index(const std::string& name) const {
  return output_index_of(kernel_->info(), name);
}

template <class T>
T OutputEvaluatorT<T>::output(int index) const {
  return tape_[static_cast<std::size_t>(kernel_->info().output_var[static_cast<std::size_t>(index)])];
}

template class OutputEvaluatorT<double>;
template class OutputEvaluatorT<long double>;
#ifdef TAYLORC_HAS_FLOAT128
template class OutputEvaluatorT<__float128>;
#endif

}  // namespace taylorc::reentry

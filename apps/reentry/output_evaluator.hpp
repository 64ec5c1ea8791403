// Output values of a HORUS kernel at one state, from an order-0 jet: the
// branch of every piecewise definition and the segment of every table chosen
// from the values (iterated: some switching arguments depend on other
// branches, e.g. Mach on the atmosphere's layer).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "runtime/kernel/kernel.hpp"
#include "runtime/kernel/scalar_math.hpp"
#include "runtime/tables/table.hpp"

namespace taylorc::reentry {

// In the kernel's number type T (double; long double and __float128 for the
// high-precision reference, reference.hpp); table data is double and
// converted per segment, as the integrators do.
template <class T>
class OutputEvaluatorT {
 public:
  explicit OutputEvaluatorT(const Kernel<T>& kernel);
  void set_tables(std::vector<std::shared_ptr<const tables::Table>> tables);
  // Evaluates all rows at (t, x); outputs then available by index.
  void evaluate(T t, const T* x, const T* params, const T* modes);
  int output_index(const std::string& name) const;  // throws if absent
  T output(int index) const;

 private:
  const Kernel<T>* kernel_;
  std::vector<std::shared_ptr<const tables::Table>> tables_;
  std::vector<T> tape_, segments_;
  std::vector<std::int32_t> branches_;
  std::vector<int> segment_index_;  // per table: the segment written to segments_
};

using OutputEvaluator = OutputEvaluatorT<double>;
extern template class OutputEvaluatorT<double>;
extern template class OutputEvaluatorT<long double>;
#ifdef TAYLORC_HAS_FLOAT128
extern template class OutputEvaluatorT<__float128>;
#endif

// The index of output `name` in info.output_names; throws
// std::invalid_argument if the model has none.
int output_index_of(const KernelInfo& info, const std::string& name);

}  // namespace taylorc::reentry

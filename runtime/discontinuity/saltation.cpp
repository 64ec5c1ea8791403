#include "runtime/discontinuity/saltation.hpp"

#include "runtime/kernel/scalar_math.hpp"

namespace taylorc::discontinuity {

namespace {

// An order-0 jet at x: the right-hand sides and every output.
template <class T>
void order0(const Kernel<T>& k, std::vector<T>& tape, const T* x, StepInputs<T> in) {
  const KernelInfo& info = k.info();
  for (int i = 0; i < info.n_states; ++i) tape[static_cast<std::size_t>(i)] = x[i];
  in.skip_outputs = 0;
  k.jet(tape.data(), 0, in);
}

}  // namespace

template <class T>
void jump_init(const KernelInfo& info, JumpScratch<T>& s) {
  const SensitivityInfo& si = info.sensitivity;
  s.tape.assign(si.active() ? static_cast<std::size_t>(info.n_vars) : 0, T(0));
  s.v.assign(static_cast<std::size_t>(si.n_base), T(0));
  s.dtau.assign(static_cast<std::size_t>(si.n_wrt()), T(0));
  s.have_dtau = false;
  s.reset_events.clear();
  s.reset_events.reserve(info.events.size());
}

template <class T>
void jump_before(const Kernel<T>& k, JumpScratch<T>& s, const T* x, const StepInputs<T>& in, int fn,
                 std::span<const int> reset_events) {
  const KernelInfo& info = k.info();
  const SensitivityInfo& si = info.sensitivity;
  order0(k, s.tape, x, in);
  const auto row = [&](int output) {
    return s.tape[static_cast<std::size_t>(info.output_var[static_cast<std::size_t>(output)])];
  };
  for (int i = 0; i < si.n_base; ++i)
    s.v[static_cast<std::size_t>(i)] = s.tape[static_cast<std::size_t>(info.der_var[static_cast<std::size_t>(i)])];
  for (int e : reset_events)
    for (const SensitivityReset& r : si.resets[static_cast<std::size_t>(e)])
      s.v[static_cast<std::size_t>(r.state)] = row(r.hdot_output);
  const int o = si.jump_output(fn);
  const T gdot = row(o + si.n_wrt());
  for (int j = 0; j < si.n_wrt(); ++j) s.dtau[static_cast<std::size_t>(j)] = -row(o + j) / gdot;
  s.have_dtau = true;
}

template <class T>
void jump_after(const Kernel<T>& k, JumpScratch<T>& s, T* x, const StepInputs<T>& in, bool stopped) {
  const KernelInfo& info = k.info();
  const SensitivityInfo& si = info.sensitivity;
  if (!stopped) order0(k, s.tape, x, in);
  for (int i = 0; i < si.n_base; ++i) {
    const T f_after = stopped ? T(0) : s.tape[static_cast<std::size_t>(info.der_var[static_cast<std::size_t>(i)])];
    const T dv = s.v[static_cast<std::size_t>(i)] - f_after;
    if (dv == T(0)) continue;  // f continuous here: no jump (and no 0 * inf)
    for (int j = 0; j < si.n_wrt(); ++j) x[si.state(i, j)] += dv * s.dtau[static_cast<std::size_t>(j)];
  }
}

#define TAYLORC_JUMP(T)                                                                                \
  template void jump_init<T>(const KernelInfo&, JumpScratch<T>&);                                      \
  template void jump_before<T>(const Kernel<T>&, JumpScratch<T>&, const T*, const StepInputs<T>&, int, \
                               std::span<const int>);                                                  \
  template void jump_after<T>(const Kernel<T>&, JumpScratch<T>&, T*, const StepInputs<T>&, bool);
TAYLORC_JUMP(double)
TAYLORC_JUMP(long double)
#ifdef TAYLORC_HAS_FLOAT128
TAYLORC_JUMP(__float128)
#endif
#undef TAYLORC_JUMP

}  // namespace taylorc::discontinuity

// BatchTaylorIntegrator: many trajectories of one model, W at a time in the
// lanes of one batch kernel call (runtime/kernel/batch_kernel.hpp; issue 12).
//
//     auto kernel = jit_compile_batch(model);           // or make_batch_interpreter
//     BatchTaylorIntegrator<double> bi(*kernel, opts);  // one order for the batch
//     bi.run(n,
//            [&](int i, TaylorIntegrator<double>& lane) {  // trajectory i
//              lane.set_params(p[i]);
//              lane.set_table("wind", winds[i]);
//              return t_end;                               // propagate_until(t_end)
//            },
//            [&](int i, const TaylorIntegrator<double>& lane, const PropagateResult<double>& r) {
//              out[i] = {lane.outcome(r), lane.state(), lane.event_log()};
//            });
//
// Each lane is a TaylorIntegrator of its own (state, time, parameters,
// modes, tables, step control, event engine with its cooldowns, and the
// discontinuity layer's State: branches, segments, event log, Zeno run).
// Per round, one batch jet for every lane in flight, then each lane takes
// one step of its propagate_until (Propagation) with its slice of the jet
// (LaneKernel: the rows a step reads, see read_rows): its own step size,
// G-stops, events and terminal outcome.
// A jet a lane needs again within a step (a branch switched at the step
// start, after an event) is the scalar kernel's. A lane whose trajectory ends
// reports it and takes the next one at once (refill), so no lane idles while
// trajectories remain.
//
// Same answers: a lane takes exactly the scalar integrator's steps with the
// scalar kernel's jets (the batch kernel's contract: lane j bit for bit the
// scalar jet), so outcomes, event logs, G-stop sequences and final states
// are those of TaylorIntegrator<T> with the batch kernel's scalar(), bit for
// bit (tests/runtime/test_batch_integrator.cpp).
//
// One BatchTaylorIntegrator per thread; the kernel may be shared.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "runtime/batch/lane_kernel.hpp"
#include "runtime/integrator/taylor_integrator.hpp"

namespace taylorc {

struct BatchStats {
  std::int64_t rounds = 0;       // batch jet calls
  std::int64_t lane_steps = 0;   // lane steps served by a batch jet
  std::int64_t scalar_jets = 0;  // jets recomputed by the scalar kernel
  std::int64_t trajectories = 0;
};

template <class T>
class BatchTaylorIntegrator {
 public:
  // Configures trajectory i on a fresh lane integrator (time 0, the
  // kernel's default parameters, modes and initial state) and returns its
  // t_end.
  using Setup = std::function<T(int index, TaylorIntegrator<T>& lane)>;
  // Trajectory i ended (propagate_until's result r).
  using Finish = std::function<void(int index, const TaylorIntegrator<T>& lane, const PropagateResult<T>& r)>;

  explicit BatchTaylorIntegrator(const BatchKernel<T>& kernel, TaylorOptions<T> options = {});

  int width() const { return width_; }
  int order() const { return order_; }

  // Trajectories 0 .. n-1, each set up, propagated and finished once, in
  // the lanes in turn (finish is called in the order they end).
  void run(int n, const Setup& setup, const Finish& finish);

  // The general form, for trajectories that are not one propagate_until
  // (a step loop with its own bookkeeping): begin sets trajectory i up on a
  // fresh lane integrator (false: nothing to fly, end at once); advance
  // takes one step of it (any calls of the integrator: the first jet is
  // the batch's) and says whether it goes on; end reports it. `lane` (0 ..
  // width-1) names the lane, for per-lane context of the caller.
  using Begin = std::function<bool(int index, int lane, TaylorIntegrator<T>& ti)>;
  using Advance = std::function<bool(int index, int lane, TaylorIntegrator<T>& ti)>;
  using End = std::function<void(int index, int lane, TaylorIntegrator<T>& ti)>;
  void run_steps(int n, const Begin& begin, const Advance& advance, const End& end);

  // Rows of the lanes' tape() the caller reads besides a step's own
  // (states, event functions, switch arguments), which are the only rows a
  // lane's tape is given from the batch jet; before run.
  void read_rows(const std::vector<int>& rows) {
    for (Lane& lane : lanes_) lane.kernel->read_rows(rows);
  }

  const BatchStats& stats() const { return stats_; }

 private:
  struct Lane {
    std::unique_ptr<LaneKernel<T>> kernel;
    std::unique_ptr<TaylorIntegrator<T>> integrator;
    int index = -1;  // trajectory in flight, -1: idle
  };

  // The next trajectory that begin() accepts into lane j (ending the ones
  // it refuses); false when none is left.
  bool refill(int j, int n, int& next, const Begin& begin, const End& end);
  // Writes lane j's state and inputs into the batch tape and input arrays.
  void load(int j, const Lane& lane);
  void compute_jets();

  const BatchKernel<T>* kernel_;
  TaylorOptions<T> options_;
  int width_ = 1;
  int order_ = 0;
  int n_states_ = 0;
  std::vector<Lane> lanes_;
  BatchVector<T> tape_;       // the batch tape, lane-minor
  BatchVector<T> lane_rows_;  // per lane the rows its step reads (LaneKernel::ready)
  std::vector<T*> lane_row_ptrs_;
  BatchVector<T> t_, params_, modes_, segments_;
  BatchVector<std::int32_t> branches_;
  BatchStats stats_;
};

extern template class BatchTaylorIntegrator<double>;

}  // namespace taylorc

// The schedule of the Compact code shape, independent of LLVM.
//
// Rows are sorted into dependency levels (a row's level is one more than its
// operands'), so that at a given order the rows of one level only read
// lower levels and their own lower orders. Within a level, rows of the same
// operation form a group computed by one shared routine, called in a loop
// over a table of operand records. Code size is then proportional to
// levels x operation kinds, not to the number of rows.
//
// Branch guards (AuxVar::guard) split the groups: a group holds rows of one
// operation and one guard, so that the emitter skips a whole group (one test
// of StepInputs::branches per level and guard) while its branch is inactive,
// and the loops stay free of per-row tests. Within a level the groups and
// selections are sorted by guard (unguarded first): rows of one level are
// independent of each other, so their order does not matter.
#pragma once

#include <compare>
#include <vector>

#include "compiler/decompose/decomposition.hpp"

namespace taylorc::llvm_backend {

struct CompactPlan {
  // The operand record of one row (row numbers; unused operands are 0).
  // A LinComb row's term: (row)_k * slots[slot], or slots[slot] alone at
  // order 0 (row < 0, a scalar term). The slot holds the term's factor with
  // its sign (+-1 for a plain term): -(c * x) == (-c) * x and a - b ==
  // a + (-b) exactly, so the row is the sum of these products from -0.0.
  struct Term {
    int row = -1;
    int slot = 0;
  };
  struct Entry {
    int w = 0, a = 0, b = 0, c = 0;
    int slot = 0;             // the row's scalar operand, an index into `slots`
    std::vector<Term> terms;  // LinComb: the terms in order
  };
  // Rows computed only while piecewise definition `piecewise` is in branch
  // `branch`, as AuxVar::guard/guard_branch; piecewise < 0: always.
  struct Guard {
    int piecewise = -1;
    int branch = -1;
    auto operator<=>(const Guard&) const = default;
  };
  struct Group {
    AuxOp op = AuxOp::Add;
    Guard guard;
    std::vector<Entry> entries;
  };
  struct Selection {
    int row = 0;
    int piecewise = 0;
    std::vector<int> args;
    Guard guard;
  };
  struct Level {
    std::vector<Group> groups;
    std::vector<Selection> selections;
  };
  // Scalar operands are loaded once per call into a small array.
  struct Slot {
    bool is_time = false;  // t; else `scalar`
    Scalar scalar;
    bool negate = false;  // -scalar (a runtime scalar subtracted in a LinComb)
  };

  std::vector<Level> step_levels;    // rows [n_states, n_step_vars)
  std::vector<Level> output_levels;  // rows only outputs need, levels above the step rows
  std::vector<Slot> slots;           // never empty (slot 0 is +0.0)
};

CompactPlan plan_compact(const Decomposition& d);

}  // namespace taylorc::llvm_backend

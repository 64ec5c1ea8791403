// The RKF5(6) tableau against the Butcher order conditions, in exact
// rational arithmetic: sum_i b_i Phi_i(tau) = 1 / gamma(tau) for every rooted
// tree tau up to order 5 for the propagated weights b (17 trees) and up to
// order 6 for the embedded weights bhat (37 trees); row sums c_i = sum_j a_ij.
// The same sums must fail at the next order (the check discriminates).
#include <gtest/gtest.h>

#include <boost/multiprecision/cpp_int.hpp>

#include <cmath>
#include <map>
#include <vector>

#include "runtime/rk/rkf56_tableau.hpp"

namespace taylorc::rk {
namespace {

using Q = boost::multiprecision::cpp_rational;
constexpr int S = Rkf56::stages;

Q q(Fraction f) { return Q(f.num, f.den); }

// A rooted tree: the multiset of its root's subtrees (sorted indices into a
// catalogue of trees of lower order).
struct Tree {
  int order = 1;
  std::vector<int> children;  // indices into the catalogue, non-decreasing
};

// All rooted trees up to max_order, by order (Butcher's enumeration:
// a tree of order n is a root with a multiset of subtrees whose orders sum to n-1).
std::vector<Tree> trees_up_to(int max_order) {
  std::vector<Tree> all{Tree{1, {}}};
  for (int n = 2; n <= max_order; ++n) {
    // Multisets of catalogue indices (non-decreasing) with orders summing to n - 1.
    const int existing = static_cast<int>(all.size());
    std::vector<int> stack;
    auto rec = [&](auto&& self, int remaining, int min_index) -> void {
      if (remaining == 0) {
        all.push_back(Tree{n, stack});
        return;
      }
      for (int i = min_index; i < existing; ++i) {
        if (all[static_cast<std::size_t>(i)].order > remaining) continue;
        stack.push_back(i);
        self(self, remaining - all[static_cast<std::size_t>(i)].order, i);
        stack.pop_back();
      }
    };
    rec(rec, n - 1, 0);
  }
  return all;
}

struct Elementary {
  std::vector<Q> phi;  // Phi_i per stage
  Q gamma;
};

// Phi_i(tau) = prod over children of (sum_j a_ij Phi_j(child)); gamma(tau) =
// |tau| prod gamma(child).
std::vector<Elementary> elementary(const std::vector<Tree>& trees) {
  std::vector<Elementary> out;
  for (const Tree& t : trees) {
    Elementary e;
    e.phi.assign(S, Q(1));
    e.gamma = Q(t.order);
    for (int c : t.children) {
      const Elementary& child = out[static_cast<std::size_t>(c)];
      for (int i = 0; i < S; ++i) {
        Q s = 0;
        for (int j = 0; j < i; ++j) s += q(Rkf56::a[i][j]) * child.phi[static_cast<std::size_t>(j)];
        e.phi[static_cast<std::size_t>(i)] *= s;
      }
      e.gamma *= child.gamma;
    }
    out.push_back(e);
  }
  return out;
}

// Order conditions of weights w satisfied, per order: {order: (satisfied, total)}.
std::map<int, std::pair<int, int>> check(const Fraction (&w)[S], int max_order) {
  const std::vector<Tree> trees = trees_up_to(max_order);
  const std::vector<Elementary> el = elementary(trees);
  std::map<int, std::pair<int, int>> out;
  for (std::size_t k = 0; k < trees.size(); ++k) {
    Q sum = 0;
    for (int i = 0; i < S; ++i) sum += q(w[i]) * el[k].phi[static_cast<std::size_t>(i)];
    auto& slot = out[trees[k].order];
    slot.second += 1;
    if (sum == Q(1) / el[k].gamma) slot.first += 1;
  }
  return out;
}

TEST(Rkf56Tableau, TreeCountsAreButchers) {
  const std::vector<Tree> t = trees_up_to(7);
  std::map<int, int> count;
  for (const Tree& x : t) ++count[x.order];
  EXPECT_EQ(count[1], 1);
  EXPECT_EQ(count[2], 1);
  EXPECT_EQ(count[3], 2);
  EXPECT_EQ(count[4], 4);
  EXPECT_EQ(count[5], 9);
  EXPECT_EQ(count[6], 20);
  EXPECT_EQ(count[7], 48);
}

TEST(Rkf56Tableau, RowSumsEqualNodes) {
  for (int i = 0; i < S; ++i) {
    Q s = 0;
    for (int j = 0; j < i; ++j) s += q(Rkf56::a[i][j]);
    EXPECT_EQ(s, q(Rkf56::c[i])) << "row " << i + 1;
    for (int j = i; j < S; ++j) EXPECT_EQ(Rkf56::a[i][j].num, 0) << "explicit: a[" << i << "][" << j << "]";
  }
}

TEST(Rkf56Tableau, FifthOrderWeightsSatisfyAllConditionsUpToOrderFive) {
  const auto r = check(Rkf56::b, 6);
  int total = 0;
  for (int p = 1; p <= 5; ++p) {
    EXPECT_EQ(r.at(p).first, r.at(p).second) << "order " << p;
    total += r.at(p).second;
  }
  EXPECT_EQ(total, 17);
  // Not a sixth-order method: some order-6 condition fails.
  EXPECT_LT(r.at(6).first, r.at(6).second);
  std::printf("  b:    order 6 conditions satisfied %d of %d\n", r.at(6).first, r.at(6).second);
}

TEST(Rkf56Tableau, SixthOrderWeightsSatisfyAllConditionsUpToOrderSix) {
  const auto r = check(Rkf56::bhat, 7);
  int total = 0;
  for (int p = 1; p <= 6; ++p) {
    EXPECT_EQ(r.at(p).first, r.at(p).second) << "order " << p;
    total += r.at(p).second;
  }
  EXPECT_EQ(total, 37);
  EXPECT_LT(r.at(7).first, r.at(7).second);
  std::printf("  bhat: order 7 conditions satisfied %d of %d\n", r.at(7).first, r.at(7).second);
}

TEST(Rkf56Tableau, ErrorWeightsAndStructure) {
  // bhat - b = 5/66 (-1, 0, 0, 0, 0, -1, 1, 1).
  const int pattern[S] = {-1, 0, 0, 0, 0, -1, 1, 1};
  for (int i = 0; i < S; ++i) EXPECT_EQ(q(Rkf56::bhat[i]) - q(Rkf56::b[i]), Q(5, 66) * pattern[i]) << i;
  // Not FSAL: the last row differs from b.
  bool fsal = true;
  for (int j = 0; j < S - 1; ++j) fsal = fsal && q(Rkf56::a[S - 1][j]) == q(Rkf56::b[j]);
  EXPECT_FALSE(fsal);
  // Decimal values as in the transcription (spot checks).
  EXPECT_DOUBLE_EQ(value_of<double>(Rkf56::a[5][2]), 3.1796875);
  EXPECT_DOUBLE_EQ(value_of<double>(Rkf56::a[7][4]), 0.38671875);
  EXPECT_DOUBLE_EQ(value_of<double>(Rkf56::b[2]), 0.3995028409090909);
  EXPECT_DOUBLE_EQ(value_of<double>(Rkf56::bhat[0]), 0.004971590909090909);
}

}  // namespace
}  // namespace taylorc::rk

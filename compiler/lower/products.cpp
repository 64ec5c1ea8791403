// Products re-associated for sharing (the DAG before emission).
//
// The lowering builds products as written, left to right: `V * sin(chi) *
// cos(gamma)` and `V * cos(chi) * cos(gamma)` are (V sin chi) cos gamma and
// (V cos chi) cos gamma, four convolutions, although V cos gamma (needed
// elsewhere anyway) would make them two more. Here every product tree is
// flattened into its factors (a monomial: the series factors with their
// multiplicities, and the factors constant over a step), and the monomials
// the model needs are rebuilt together: the pair of series factors that
// occurs in the most monomials (at least two) becomes one product, shared,
// until no pair is shared; the rest of each monomial is multiplied out, the
// product of its constant factors last (one one-term `Scale` row). A product of n series
// factors never costs more than the n - 1 convolutions of the left-to-right
// form. Rounding may differ in the last bits (another association).
#include <algorithm>
#include <map>
#include <unordered_map>
#include <utility>

#include "compiler/lower/dag.hpp"

namespace taylorc::lower {

namespace {

bool is_reciprocal(const Node& n) {
  return !n.is_state && n.op == AuxOp::ScalarDiv && n.scalar == Scalar{Scalar::Kind::Const, 1.0, -1};
}

constexpr long kMaxFactors = 64;

class Reassociation {
 public:
  explicit Reassociation(Dag& dag) : dag_(dag), n0_(dag.size()) {}

  std::vector<int> run(const std::vector<int>& roots) {
    const auto n = static_cast<std::size_t>(n0_);
    // a / x is a * (1/x) where the model has 1/x anyway: one more term per
    // order than the division, one division fewer, and (1/x) a factor to share.
    std::unordered_map<int, int> reciprocal_of;
    for (int id = 0; id < n0_; ++id)
      if (is_reciprocal(dag_.node(id))) reciprocal_of.emplace(dag_.node(id).args[0], id);
    divisor_.assign(n, -1);
    users_.assign(n, {});
    root_use_.assign(n, false);
    for (int r : roots) root_use_[static_cast<std::size_t>(r)] = true;
    reachable_ = dag_.visit_reachable(roots, [&](int id) {
      for (int a : dag_.node(id).args) users_[static_cast<std::size_t>(a)].push_back(id);
    });
    for (int id = 0; id < n0_; ++id) {
      const Node& nd = dag_.node(id);
      if (!reachable_[static_cast<std::size_t>(id)] || nd.is_state || nd.op != AuxOp::Div) continue;
      if (auto it = reciprocal_of.find(nd.args[1]);
          it != reciprocal_of.end() && reachable_[static_cast<std::size_t>(it->second)])
        divisor_[static_cast<std::size_t>(id)] = it->second;
    }
    constant_.assign(n, false);
    for (int id = 0; id < n0_; ++id) {  // operands have smaller ids than their users
      const Node& nd = dag_.node(id);
      bool c = !nd.is_state && nd.op != AuxOp::Time;
      for (int a : nd.args) c = c && constant_[static_cast<std::size_t>(a)];
      constant_[static_cast<std::size_t>(id)] = c;
    }
    // Factor counts of the product trees; a model with huge ones (powers of
    // powers) keeps its products as written.
    std::vector<long> leaves(n, 1);
    for (int id = 0; id < n0_; ++id) {
      if (!is_product(id)) continue;
      const auto [f0, f1] = factors(id);
      auto l = [&](int a) { return is_product(a) ? leaves[static_cast<std::size_t>(a)] : 1L; };
      leaves[static_cast<std::size_t>(id)] = std::min(kMaxFactors + 1, l(f0) + l(f1));
      if (reachable_[static_cast<std::size_t>(id)] && leaves[static_cast<std::size_t>(id)] > kMaxFactors) return roots;
    }
    for (int id = 0; id < n0_; ++id)
      if (reachable_[static_cast<std::size_t>(id)] && is_product(id) && required(id)) {
        Monomial m;
        flatten(id, m);
        std::sort(m.series.begin(), m.series.end());
        monomials_.emplace(id, std::move(m));
      }
    share_pairs();
    // Rebuild in id order: operands first, so no recursion over the DAG's depth
    // (a reciprocal factor newer than its division is rebuilt when needed).
    new_id_.assign(n, -1);
    for (int id = 0; id < n0_; ++id)
      if (reachable_[static_cast<std::size_t>(id)]) rebuild(id);
    std::vector<int> out;
    out.reserve(roots.size());
    for (int r : roots) out.push_back(new_id_[static_cast<std::size_t>(r)]);
    return out;
  }

 private:
  // Factors are old DAG ids (< n0_) or shared pairs (n0_ + index into pairs_).
  struct Monomial {
    std::vector<int> series;     // sorted, repeated by multiplicity
    std::vector<int> constants;  // factors constant over a step
  };

  // A product whose value is needed as such (not only inside one other product).
  bool required(int id) const {
    const auto& u = users_[static_cast<std::size_t>(id)];
    return root_use_[static_cast<std::size_t>(id)] || u.size() != 1 || !is_product(u[0]);
  }

  // Products: Mul, Square, and Div by a series whose reciprocal the model has.
  bool is_product(int id) const {
    const Node& nd = dag_.node(id);
    return !nd.is_state &&
           (nd.op == AuxOp::Mul || nd.op == AuxOp::Square || (id < n0_ && divisor_[static_cast<std::size_t>(id)] >= 0));
  }
  std::pair<int, int> factors(int id) const {
    const Node& nd = dag_.node(id);
    if (nd.op == AuxOp::Square) return {nd.args[0], nd.args[0]};
    if (nd.op == AuxOp::Div) return {nd.args[0], divisor_[static_cast<std::size_t>(id)]};
    return {nd.args[0], nd.args[1]};
  }

  void flatten(int id, Monomial& m) const {
    std::vector<int> stack{id};
    while (!stack.empty()) {
      const int f = stack.back();
      stack.pop_back();
      if (is_product(f)) {
        const auto [f0, f1] = factors(f);
        stack.push_back(f0);
        stack.push_back(f1);
      } else {
        (constant_[static_cast<std::size_t>(f)] ? m.constants : m.series).push_back(f);
      }
    }
  }

  static bool has_pair(const std::vector<int>& s, int a, int b) {
    auto ia = std::lower_bound(s.begin(), s.end(), a);
    if (ia == s.end() || *ia != a) return false;
    if (a == b) return ia + 1 != s.end() && *(ia + 1) == a;
    return std::binary_search(s.begin(), s.end(), b);
  }

  // Greedy: the series pair in the most monomials (of three or more factors,
  // or equal to a whole two-factor monomial) becomes one shared product.
  void share_pairs() {
    for (;;) {
      std::map<std::pair<int, int>, int> count;
      for (const auto& [id, m] : monomials_) {
        const auto& s = m.series;
        if (s.size() == 2) {
          ++count[{s[0], s[1]}];
          continue;
        }
        if (s.size() < 3) continue;
        for (std::size_t i = 0; i < s.size();) {
          std::size_t j = i;
          while (j < s.size() && s[j] == s[i]) ++j;
          if (j - i >= 2) ++count[{s[i], s[i]}];
          for (std::size_t k = j; k < s.size(); ++k)
            if (k == j || s[k] != s[k - 1]) ++count[{s[i], s[k]}];
          i = j;
        }
      }
      std::pair<int, int> best{-1, -1};
      int best_n = 1;
      for (const auto& [p, c] : count)
        if (c > best_n) {
          best_n = c;
          best = p;
        }
      if (best.first < 0) return;
      const int p = n0_ + static_cast<int>(pairs_.size());
      pairs_.push_back(best);
      bool reduced = false;
      for (auto& [id, m] : monomials_) {
        auto& s = m.series;
        if (s.size() < 3 || !has_pair(s, best.first, best.second)) continue;
        s.erase(std::lower_bound(s.begin(), s.end(), best.first));
        s.erase(std::lower_bound(s.begin(), s.end(), best.second));
        s.insert(std::upper_bound(s.begin(), s.end(), p), p);
        reduced = true;
      }
      if (!reduced) return;  // only whole two-factor monomials (CSE has them already)
    }
  }

  int product(int a, int b) {
    Node nd;
    if (a == b) {
      // sqrt(x)^2 = x, as the lowering does.
      const Node& x = dag_.node(a);
      if (!x.is_state && x.op == AuxOp::Sqrt) return x.args[0];
      nd.op = AuxOp::Square;
      nd.args = {a};
    } else {
      nd.op = AuxOp::Mul;
      nd.args = {a, b};
    }
    return dag_.intern(std::move(nd));
  }

  int rebuild(int id) {
    int& done = new_id_[static_cast<std::size_t>(id)];
    if (done >= 0) return done;
    const Node& old = dag_.node(id);
    int out = id;
    if (auto it = monomials_.find(id); it != monomials_.end()) {
      out = multiply_out(it->second);
    } else if (!old.is_state && !(is_product(id) && !required(id))) {
      Node nd = old;
      for (int& a : nd.args) a = rebuild(a);
      out = dag_.intern(std::move(nd));
    }
    new_id_[static_cast<std::size_t>(id)] = out;
    return out;
  }

  // The new-DAG node of a factor.
  int factor(int f) {
    if (f < n0_) return rebuild(f);
    auto& done = pair_node_[f];
    if (done == 0) {
      const auto [a, b] = pairs_[static_cast<std::size_t>(f - n0_)];
      done = 1 + product(factor(a), factor(b));
    }
    return done - 1;
  }

  // f^e by squarings, as the lowering's integer powers.
  int power(int f, int e) {
    if (e == 1) return f;
    const int sq = product(power(f, e / 2), power(f, e / 2));
    return e % 2 == 0 ? sq : product(sq, f);
  }

  int multiply_out(const Monomial& m) {
    int acc = -1;
    for (std::size_t i = 0; i < m.series.size();) {
      std::size_t j = i;
      while (j < m.series.size() && m.series[j] == m.series[i]) ++j;
      const int p = power(factor(m.series[i]), static_cast<int>(j - i));
      acc = acc < 0 ? p : product(acc, p);
      i = j;
    }
    // The constant factors as one constant row (shared by every monomial with
    // the same ones), then one single-term Scale.
    std::vector<int> constants = m.constants;
    std::sort(constants.begin(), constants.end());
    int c = -1;
    for (int f : constants) c = c < 0 ? factor(f) : product(c, factor(f));
    return acc < 0 ? c : c < 0 ? acc : product(acc, c);
  }

  Dag& dag_;
  const int n0_;
  std::vector<bool> reachable_, root_use_, constant_;
  std::vector<int> divisor_;  // per Div node: the reciprocal node of its divisor, or -1
  std::vector<std::vector<int>> users_;
  std::map<int, Monomial> monomials_;  // old id of a required product -> its factors
  std::vector<std::pair<int, int>> pairs_;
  std::unordered_map<int, int> pair_node_;  // shared pair -> 1 + its node
  std::vector<int> new_id_;
};

}  // namespace

std::vector<int> reassociate_products(Dag& dag, const std::vector<int>& roots) { return Reassociation(dag).run(roots); }

}  // namespace taylorc::lower

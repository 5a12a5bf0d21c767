// The tableaus of the fast paths checked against their defining conditions, on the constants
// the steps use (explicit_pairs.hpp: Dopri5Step, Bs3Step; rosenbrock_step.hpp: Ros34pw2Step).
//
// A convergence test (embedded_pairs_order_test.cpp) sees a wrong coefficient only through the
// error it causes, and some are nearly invisible there: Dormand-Prince's b_2 = 0, so c_2 enters
// the solution only through the a_i2 of later stages, and c_2 = 0.2002 for 1/5 still showed
// orders 5 and 4. Here each condition is an identity in exact arithmetic, evaluated in double:
//   - the row sums c_i = Σ_j a_ij (the stage times the steps use);
//   - the Runge-Kutta order conditions Σ b_i Φ_i(τ) = 1/γ(τ) of every rooted tree τ up to the
//     order of the weights b (Butcher; Hairer, Nørsett & Wanner I, Sec. II.2), and up to the
//     embedded order for the embedded weights b̂ = b − e;
//   - for ROS34PW2, the conditions of a Rosenbrock-W method of order 3 (the weights b) and 2
//     (b̂), its stiff accuracy, and L-stability.
// The tolerance is a few rounding errors of the terms summed (n ε Σ|term|), around 1e-15.
#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <cstddef>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "ehs/core/sim/explicit_pairs.hpp"
#include "ehs/core/sim/rosenbrock_step.hpp"

namespace ehs {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

/// A sum that also keeps Σ|term|, for its rounding tolerance.
struct Sum {
  double value = 0.0;
  double magnitude = 0.0;
  int terms = 0;
  void add(double t) {
    value += t;
    magnitude += std::abs(t);
    ++terms;
  }
  [[nodiscard]] double tolerance() const { return 4.0 * (terms + 1) * kEps * std::max(magnitude, 1.0); }
};

/// An explicit tableau: a (strictly lower), c, and weights.
struct Tableau {
  std::string name;
  std::vector<std::vector<double>> a;  // s × s, a[i][j] = 0 for j ≥ i
  std::vector<double> c;
  std::vector<double> b;
  std::vector<double> b_hat;
  int order = 0;
  int embedded_order = 0;
};

/// A rooted tree as the list of its subtrees (a leaf has none).
struct Tree {
  std::vector<Tree> children;
  [[nodiscard]] int order() const {
    int n = 1;
    for (const auto& t : children) n += t.order();
    return n;
  }
  /// γ(τ) = |τ| Π γ(τ_k): the exact solution's Φ is 1/γ.
  [[nodiscard]] double density() const {
    double g = order();
    for (const auto& t : children) g *= t.density();
    return g;
  }
};

/// Every rooted tree of order 1 … p, each once. A tree is its root and a multiset of
/// subtrees; listing subtrees by a canonical index, non-decreasing, gives each tree once.
std::vector<Tree> trees_up_to(int p) {
  std::vector<Tree> all{Tree{}};  // the leaf, order 1
  // Trees of order n: a root with children of total order n − 1, chosen non-decreasingly by
  // index in `all` (which holds every tree of order < n when order n is formed).
  for (int n = 2; n <= p; ++n) {
    const std::size_t known = all.size();
    std::vector<Tree> made;
    std::function<void(int, std::size_t, std::vector<Tree>&)> pick = [&](int left, std::size_t from,
                                                                         std::vector<Tree>& kids) {
      if (left == 0) {
        made.push_back(Tree{kids});
        return;
      }
      for (std::size_t k = from; k < known; ++k) {
        const int o = all[k].order();
        if (o > left) continue;
        kids.push_back(all[k]);
        pick(left - o, k, kids);
        kids.pop_back();
      }
    };
    std::vector<Tree> kids;
    pick(n - 1, 0, kids);
    all.insert(all.end(), made.begin(), made.end());
  }
  return all;
}

/// Φ_i(τ) for every stage i: Π over the subtrees τ_k of Σ_j a_ij Φ_j(τ_k) (1 for a leaf).
std::vector<double> stage_weights(const Tableau& tab, const Tree& tree) {
  const std::size_t s = tab.b.size();
  std::vector<double> phi(s, 1.0);
  for (const auto& child : tree.children) {
    const std::vector<double> sub = stage_weights(tab, child);
    for (std::size_t i = 0; i < s; ++i) {
      double sum = 0.0;
      for (std::size_t j = 0; j < i; ++j) sum += tab.a[i][j] * sub[j];
      phi[i] *= sum;
    }
  }
  return phi;
}

void expect_row_sums(const Tableau& tab) {
  for (std::size_t i = 0; i < tab.c.size(); ++i) {
    Sum s;
    for (std::size_t j = 0; j < i; ++j) s.add(tab.a[i][j]);
    EXPECT_NEAR(s.value, tab.c[i], s.tolerance()) << tab.name << ": c_" << i + 1 << " ≠ Σ_j a_" << i + 1 << "j";
  }
}

void expect_order_conditions(const Tableau& tab, const std::vector<double>& w, int order, const char* which) {
  int checked = 0;
  for (const Tree& tree : trees_up_to(order)) {
    const std::vector<double> phi = stage_weights(tab, tree);
    Sum s;
    for (std::size_t i = 0; i < w.size(); ++i) s.add(w[i] * phi[i]);
    EXPECT_NEAR(s.value, 1.0 / tree.density(), s.tolerance())
        << tab.name << " " << which << ": a tree of order " << tree.order() << ", γ = " << tree.density();
    ++checked;
  }
  // 1, 2, 4, 8, 17 trees of orders 1 … 5.
  const int expected[] = {0, 1, 2, 4, 8, 17};
  EXPECT_EQ(checked, expected[order]) << tab.name;
}

Tableau dopri5() {
  using D = detail::Dopri5Step<1>;
  Tableau t;
  t.name = "dopri5";
  t.a = {{0, 0, 0, 0, 0, 0, 0},
         {D::a21, 0, 0, 0, 0, 0, 0},
         {D::a31, D::a32, 0, 0, 0, 0, 0},
         {D::a41, D::a42, D::a43, 0, 0, 0, 0},
         {D::a51, D::a52, D::a53, D::a54, 0, 0, 0},
         {D::a61, D::a62, D::a63, D::a64, D::a65, 0, 0},
         // FSAL: the seventh stage is f at the new point, its row the weights b.
         {D::b1, 0, D::b3, D::b4, D::b5, D::b6, 0}};
  t.c = {0.0, D::c2, D::c3, D::c4, D::c5, 1.0, 1.0};
  t.b = {D::b1, 0.0, D::b3, D::b4, D::b5, D::b6, 0.0};
  // b̂ = b − e; e_2 = 0.
  t.b_hat = {D::b1 - D::e1, 0.0, D::b3 - D::e3, D::b4 - D::e4, D::b5 - D::e5, D::b6 - D::e6, -D::e7};
  t.order = 5;
  t.embedded_order = 4;
  return t;
}

Tableau bs3() {
  using B = detail::Bs3Step<1>;
  Tableau t;
  t.name = "bs3";
  t.a = {{0, 0, 0, 0}, {B::a21, 0, 0, 0}, {0, B::a32, 0, 0}, {B::b1, B::b2, B::b3, 0}};
  t.c = {0.0, B::c2, B::c3, 1.0};
  t.b = {B::b1, B::b2, B::b3, 0.0};
  t.b_hat = {B::b1 - B::e1, B::b2 - B::e2, B::b3 - B::e3, -B::e4};
  t.order = 3;
  t.embedded_order = 2;
  return t;
}

TEST(TableauConditions, TreesAreCountedRight) {
  // 1, 1, 2, 4, 9 trees of order exactly 1 … 5 (OEIS A000081), so 17 up to order 5.
  EXPECT_EQ(trees_up_to(5).size(), 17u);
  EXPECT_EQ(trees_up_to(4).size(), 8u);
  EXPECT_EQ(trees_up_to(3).size(), 4u);
}

TEST(TableauConditions, Dopri5RowSumsAndOrdersFiveAndFour) {
  const Tableau t = dopri5();
  expect_row_sums(t);
  expect_order_conditions(t, t.b, t.order, "b");
  expect_order_conditions(t, t.b_hat, t.embedded_order, "b̂");
}

TEST(TableauConditions, Bs3RowSumsAndOrdersThreeAndTwo) {
  const Tableau t = bs3();
  expect_row_sums(t);
  expect_order_conditions(t, t.b, t.order, "b");
  expect_order_conditions(t, t.b_hat, t.embedded_order, "b̂");
}

// ROS34PW2 in the form of rosenbrock_step.hpp: (I − hγJ) K_i = h f(x + Σ_{j<i} a_ij K_j)
// + h J Σ_{j<i} g_ij K_j + h² γ_i ∂f/∂t. With g_ii = γ and β_ij = a_ij + g_ij, the conditions
// of a Rosenbrock method (exact J; Hairer & Wanner II, Table IV.7.1) of order 3 are
//   Σ b_i = 1,  Σ b_i β'_i = 1/2 − γ,  Σ b_i α_i² = 1/3,  Σ b_i β_ij β'_j = 1/6 − γ + γ²
// (β'_i = Σ_{j<i} β_ij), and a W-method (any matrix in place of J) splits them by the trees
// in which the matrix appears (γ_i = Σ_{j≤i} g_ij, α_i = Σ_j a_ij):
//   order 2: Σ b_i α_i = 1/2,  Σ b_i γ_i = 0;
//   order 3: Σ b_i a_ij α_j = 1/6,  Σ b_i g_ij γ_j = 0,  Σ b_i g_ij α_j = 0,  Σ b_i a_ij γ_j = 0.
// Rang & Angermann's b satisfy all of them (order 3 as a W-method); b̂ those of order 2.
struct Ros {
  using R = detail::Ros34pw2Step<1>;
  double a[4][4] = {{0, 0, 0, 0}, {R::a21, 0, 0, 0}, {R::a31, R::a32, 0, 0}, {0, 0, R::a43, 0}};
  double g[4][4] = {{R::gamma, 0, 0, 0},
                    {R::g21, R::gamma, 0, 0},
                    {R::g31, R::g32, R::gamma, 0},
                    {R::g41, R::g42, R::g43, R::gamma}};
  double b[4] = {R::b1, R::b2, R::b3, R::b4};
  double bh[4] = {R::bh1, R::bh2, R::bh3, R::bh4};
  // What the step uses for the stage times and the ∂f/∂t coefficients.
  double alpha[4] = {0.0, R::alpha2, R::alpha3, 1.0};
  double gamma_i[4] = {R::gamma1, R::gamma2, R::gamma3, R::gamma4};

  [[nodiscard]] double beta(int i, int j) const { return a[i][j] + g[i][j]; }
  [[nodiscard]] double beta_prime(int i) const {
    double s = 0.0;
    for (int j = 0; j < i; ++j) s += beta(i, j);
    return s;
  }
};

/// Σ_i w_i f(i) with its rounding tolerance.
template <class F>
Sum weighted(const double (&w)[4], F f) {
  Sum s;
  for (int i = 0; i < 4; ++i) s.add(w[i] * f(i));
  return s;
}

#define EXPECT_CONDITION(sum, want, what)                                  \
  do {                                                                     \
    const Sum s_ = (sum);                                                  \
    EXPECT_NEAR(s_.value, (want), s_.tolerance()) << (what);               \
  } while (false)

TEST(TableauConditions, Ros34pw2StageTimesAndTimeCoefficients) {
  const Ros r;
  for (int i = 0; i < 4; ++i) {
    Sum alpha, gamma;
    for (int j = 0; j < i; ++j) alpha.add(r.a[i][j]);
    for (int j = 0; j <= i; ++j) gamma.add(r.g[i][j]);
    EXPECT_NEAR(r.alpha[i], alpha.value, alpha.tolerance()) << "α_" << i + 1;
    EXPECT_NEAR(r.gamma_i[i], gamma.value, gamma.tolerance()) << "γ_" << i + 1;
  }
}

TEST(TableauConditions, Ros34pw2IsARosenbrockWMethodOfOrderThreeWithAnEmbeddedTwo) {
  const Ros r;
  const double gm = Ros::R::gamma;
  auto alpha = [&](int i) { return r.alpha[i]; };
  auto gamma_sum = [&](int i) { return r.gamma_i[i]; };
  auto a_alpha = [&](int i) {
    double s = 0.0;
    for (int j = 0; j < i; ++j) s += r.a[i][j] * r.alpha[j];
    return s;
  };
  auto a_gamma = [&](int i) {
    double s = 0.0;
    for (int j = 0; j < i; ++j) s += r.a[i][j] * r.gamma_i[j];
    return s;
  };
  auto g_alpha = [&](int i) {
    double s = 0.0;
    for (int j = 0; j <= i; ++j) s += r.g[i][j] * r.alpha[j];
    return s;
  };
  auto g_gamma = [&](int i) {
    double s = 0.0;
    for (int j = 0; j <= i; ++j) s += r.g[i][j] * r.gamma_i[j];
    return s;
  };
  auto beta_beta = [&](int i) {
    double s = 0.0;
    for (int j = 0; j < i; ++j) s += r.beta(i, j) * r.beta_prime(j);
    return s;
  };
  for (const auto* w : {&r.b, &r.bh}) {
    const bool main = w == &r.b;
    const std::string name = main ? "b: " : "b̂: ";
    EXPECT_CONDITION(weighted(*w, [](int) { return 1.0; }), 1.0, name + "Σ w_i = 1");
    EXPECT_CONDITION(weighted(*w, [&](int i) { return r.beta_prime(i); }), 0.5 - gm, name + "Σ w_i β'_i = 1/2 − γ");
    EXPECT_CONDITION(weighted(*w, alpha), 0.5, name + "Σ w_i α_i = 1/2");
    EXPECT_CONDITION(weighted(*w, gamma_sum), 0.0, name + "Σ w_i γ_i = 0");
    if (!main) continue;
    EXPECT_CONDITION(weighted(*w, [&](int i) { return r.alpha[i] * r.alpha[i]; }), 1.0 / 3, "Σ b_i α_i² = 1/3");
    EXPECT_CONDITION(weighted(*w, beta_beta), 1.0 / 6 - gm + gm * gm, "Σ b_i β_ij β'_j = 1/6 − γ + γ²");
    EXPECT_CONDITION(weighted(*w, a_alpha), 1.0 / 6, "Σ b_i a_ij α_j = 1/6");
    EXPECT_CONDITION(weighted(*w, g_gamma), 0.0, "Σ b_i g_ij γ_j = 0");
    EXPECT_CONDITION(weighted(*w, g_alpha), 0.0, "Σ b_i g_ij α_j = 0");
    EXPECT_CONDITION(weighted(*w, a_gamma), 0.0, "Σ b_i a_ij γ_j = 0");
  }
  // …and the embedded weights are of order 2 only: they differ from b at order 3.
  EXPECT_GT(std::abs(weighted(r.bh, [&](int i) { return r.alpha[i] * r.alpha[i]; }).value - 1.0 / 3), 1e-2);
}

// Stiffly accurate: the last stage's point is the new point (b_i = a_4i + g_4i, b_4 = γ, α_4 = 1,
// γ_4 = 0), so the stability function R(z) = 1 + z bᵀ(I − zB)⁻¹𝟙 (B_ij = β_ij, B_ii = γ) vanishes
// at infinity: L-stable, with |R(iy)| ≤ 1 on the imaginary axis (A-stable).
TEST(TableauConditions, Ros34pw2IsStifflyAccurateAndLStable) {
  const Ros r;
  for (int j = 0; j < 3; ++j) EXPECT_NEAR(r.b[j], r.a[3][j] + r.g[3][j], 4 * kEps) << "b_" << j + 1;
  EXPECT_EQ(r.b[3], Ros::R::gamma);
  EXPECT_NEAR(r.gamma_i[3], 0.0, 8 * kEps);
  using C = std::complex<double>;
  auto R = [&](C z) {
    // Solve (I − zB) v = 𝟙 by forward substitution (B lower triangular).
    C v[4];
    for (int i = 0; i < 4; ++i) {
      C rhs = 1.0;
      for (int j = 0; j < i; ++j) rhs += z * r.beta(i, j) * v[j];
      v[i] = rhs / (1.0 - z * Ros::R::gamma);
    }
    C s = 0.0;
    for (int i = 0; i < 4; ++i) s += r.b[i] * v[i];
    return 1.0 + z * s;
  };
  EXPECT_LT(std::abs(R(C(-1e12, 0.0))), 1e-9);
  for (double y = 1e-3; y < 1e6; y *= 1.7) EXPECT_LE(std::abs(R(C(0.0, y))), 1.0 + 1e-12) << "y = " << y;
  for (double x = -1e-3; x > -1e6; x *= 1.9) EXPECT_LT(std::abs(R(C(x, 0.0))), 1.0) << "x = " << x;
  // R(z) = e^z + O(z⁴) near 0 (order 3): halving z divides the gap by 16.
  const C z(1e-2, 1e-2);
  const double gap = std::abs(R(z) - std::exp(z)), half_gap = std::abs(R(z / 2.0) - std::exp(z / 2.0));
  EXPECT_NEAR(std::log2(gap / half_gap), 4.0, 0.1) << gap << " " << half_gap;
}

}  // namespace
}  // namespace ehs

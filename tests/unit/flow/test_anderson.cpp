// Anderson mixing of a slow linear fixed-point iteration (damped Jacobi on a 1D Poisson problem) against
// the direct solution, and its sums split over segments.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>

#include "freeflight/flow/anderson.hpp"

using namespace freeflight::flow;

namespace {

/// x <- x + omega D^-1 (b - A x) for the n-point second-difference matrix A (Dirichlet ends): its
/// slowest mode decays by 1 - omega (1 - cos(pi / (n + 1))) per iteration, 0.99853 at n = 40, omega 0.5.
struct Poisson {
  int n;
  Eigen::VectorXd b;
  explicit Poisson(int size) : n(size), b(size) {
    for (int i = 0; i < n; ++i) b[i] = std::sin(0.3 * i) + 0.1 * i;
  }
  Eigen::VectorXd apply(const Eigen::VectorXd& x) const {
    Eigen::VectorXd y = 2.0 * x;
    for (int i = 0; i < n; ++i) {
      if (i > 0) y[i] -= x[i - 1];
      if (i + 1 < n) y[i] -= x[i + 1];
    }
    return y;
  }
  void step(std::vector<double>& v) const {
    Eigen::Map<Eigen::VectorXd> x(v.data(), n);
    const Eigen::VectorXd r = b - apply(x);
    x += 0.5 * r / 2.0;
  }
  Eigen::VectorXd exact() const {
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n);
    for (int i = 0; i < n; ++i) A.col(i) = apply(Eigen::VectorXd::Unit(n, i));
    return A.ldlt().solve(b);
  }
};

/// Sums the slots of each id in id order (what the flow system's reduction does over the ranks).
std::vector<double> by_id(std::vector<double>& slots, int width) {
  std::vector<double> total(static_cast<std::size_t>(width), 0.0);
  for (std::size_t s = 0; s < slots.size(); ++s) total[s % static_cast<std::size_t>(width)] += slots[s];
  return total;
}

/// Iterations of x <- G(x) (mixed with `depth`, 0: plain) until |x - exact| < tol, at most `cap`.
int iterations(const Poisson& P, int depth, std::vector<AndersonMixer::Segment> segments, std::size_t replicated,
               double tol, int cap, std::vector<double>* last = nullptr) {
  const Eigen::VectorXd exact = P.exact();
  std::vector<double> x(static_cast<std::size_t>(P.n), 0.0), g;
  AndersonMixer mixer(std::max(depth, 1), x.size(), std::move(segments), 3, replicated);
  for (int k = 1; k <= cap; ++k) {
    g = x;
    P.step(g);
    if (depth > 0) mixer.mix(x, g, by_id);
    x = g;
    if ((Eigen::Map<const Eigen::VectorXd>(x.data(), P.n) - exact).norm() < tol * exact.norm()) {
      if (last) *last = x;
      return k;
    }
  }
  if (last) *last = x;
  return cap + 1;
}

}  // namespace

TEST(Anderson, MixingConvergesASlowLinearIterationInAFractionOfTheSweeps) {
  const Poisson P(40);
  const std::vector<AndersonMixer::Segment> whole{{0, 0, 40}};
  const int plain = iterations(P, 0, whole, 40, 1e-8, 20000);
  const int mixed = iterations(P, 10, whole, 40, 1e-8, 20000);
  const int deeper = iterations(P, 20, whole, 40, 1e-8, 20000);
  // Plain damped Jacobi needs about ln(1e8) / 0.00147 = 12 600 sweeps (measured 12 540); mixing the last 10 or 20 (a restarted
  // GMRES of that length, in effect) far fewer.
  EXPECT_GT(plain, 12000);
  EXPECT_LT(mixed, plain / 5);
  EXPECT_LT(deeper, mixed);
  std::printf("plain %d, depth 10 %d, depth 20 %d sweeps to 1e-8\n", plain, mixed, deeper);
}

/// The iterate after `k` mixed sweeps from zero.
std::vector<double> after(const Poisson& P, int k, std::vector<AndersonMixer::Segment> segments, std::size_t replicated) {
  std::vector<double> x(static_cast<std::size_t>(P.n), 0.0), g;
  AndersonMixer mixer(8, x.size(), std::move(segments), 3, replicated);
  for (int it = 0; it < k; ++it) {
    g = x;
    P.step(g);
    mixer.mix(x, g, by_id);
    x = g;
  }
  return x;
}

TEST(Anderson, SegmentsAndAReplicatedTailGiveTheSameIteratesAsOneSegmentToRoundOff) {
  const Poisson P(40);
  const std::vector<double> one = after(P, 40, {{0, 0, 40}}, 40);
  const std::vector<double> split = after(P, 40, {{2, 0, 13}, {0, 13, 27}, {1, 27, 40}}, 40);
  const std::vector<double> tail = after(P, 40, {{0, 0, 35}}, 35);  // the last 5 added after the reduction
  double scale = 0.0;
  for (double v : one) scale = std::max(scale, std::abs(v));
  for (std::size_t i = 0; i < one.size(); ++i) {
    EXPECT_NEAR(one[i], split[i], 1e-9 * scale);
    EXPECT_NEAR(one[i], tail[i], 1e-9 * scale);
  }
  // And the same segments summed in the same order give the same bits.
  EXPECT_EQ(split, after(P, 40, {{2, 0, 13}, {0, 13, 27}, {1, 27, 40}}, 40));
}

TEST(Anderson, AHistoryThatMakesTheResidualGrowIsDropped) {
  // A map that is a contraction on most steps but throws the iterate far away once: the mixer must restart
  // (not extrapolate from the wild column) and still converge.
  const Poisson P(20);
  std::vector<double> x(20, 0.0), g;
  AndersonMixer mixer(5, 20, {{0, 0, 20}}, 20, /*replicated_begin=*/20);
  for (int k = 1; k <= 400; ++k) {
    g = x;
    P.step(g);
    if (k == 30)
      for (double& v : g) v += 1e4;
    mixer.mix(x, g, by_id);
    x = g;
  }
  EXPECT_GE(mixer.restarts(), 1);
  const Eigen::VectorXd e = Eigen::Map<const Eigen::VectorXd>(x.data(), 20) - P.exact();
  EXPECT_LT(e.norm(), 1e-6 * P.exact().norm());
}

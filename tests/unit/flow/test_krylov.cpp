// GMRES against a direct solve of small nonsymmetric systems.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>

#include "freeflight/flow/krylov.hpp"

using namespace freeflight::flow;

namespace {

/// A nonsymmetric, non-normal matrix (a convection-diffusion stencil plus random coupling) and its
/// Jacobi preconditioner, as GMRES operators.
struct Problem {
  Eigen::MatrixXd A;
  Eigen::VectorXd b;
  explicit Problem(int n) : A(Eigen::MatrixXd::Zero(n, n)), b(n) {
    std::mt19937 g(3);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int i = 0; i < n; ++i) {
      A(i, i) = 2.5 + 0.5 * u(g);
      if (i > 0) A(i, i - 1) = -1.0;
      if (i + 1 < n) A(i, i + 1) = -0.5;
      A(i, (i * 7 + 3) % n) += 0.2 * u(g);
      b[i] = u(g);
    }
  }
  KrylovOperators ops(int* applications) const {
    KrylovOperators o;
    o.apply = [this, applications](const std::vector<double>& x, std::vector<double>& y) {
      const Eigen::VectorXd r = A * Eigen::Map<const Eigen::VectorXd>(x.data(), static_cast<long>(x.size()));
      y.assign(r.data(), r.data() + r.size());
      ++*applications;
    };
    o.precondition = [this](const std::vector<double>& v, std::vector<double>& z) {
      z.resize(v.size());
      for (std::size_t i = 0; i < v.size(); ++i) z[i] = v[i] / A(static_cast<long>(i), static_cast<long>(i));
    };
    o.dot = [](const std::vector<double>& a, const std::vector<double>& c) {
      double s = 0;
      for (std::size_t i = 0; i < a.size(); ++i) s += a[i] * c[i];
      return s;
    };
    return o;
  }
  std::vector<double> rhs() const { return {b.data(), b.data() + b.size()}; }
  double true_residual(const std::vector<double>& x) const {
    return (b - A * Eigen::Map<const Eigen::VectorXd>(x.data(), static_cast<long>(x.size()))).norm();
  }
};

}  // namespace

TEST(Gmres, FullCycleSolvesToTheDirectSolution) {
  const Problem p(60);
  int applications = 0;
  std::vector<double> x;
  const KrylovResult r = gmres(p.ops(&applications), p.rhs(), x, {60, 60, 1e-11});
  ASSERT_TRUE(r.converged) << r.iterations << " " << r.final_norm / r.initial_norm;
  const Eigen::VectorXd exact = p.A.partialPivLu().solve(p.b);
  double err = 0;
  for (int i = 0; i < 60; ++i) err = std::max(err, std::abs(x[i] - exact[i]));
  EXPECT_LT(err, 1e-10);
  EXPECT_EQ(r.iterations, applications);
  EXPECT_LE(r.iterations, 60);
  // The Arnoldi estimate of the residual is the true one.
  EXPECT_NEAR(r.final_norm, p.true_residual(x), 1e-10 * p.b.norm());
  EXPECT_DOUBLE_EQ(r.initial_norm, p.b.norm());
}

TEST(Gmres, RestartedCyclesReachTheToleranceAndStopAtTheBudget) {
  const Problem p(80);
  int applications = 0;
  std::vector<double> x;
  const KrylovResult r = gmres(p.ops(&applications), p.rhs(), x, {6, 400, 1e-8});
  ASSERT_TRUE(r.converged) << r.iterations << " " << r.final_norm / r.initial_norm;
  EXPECT_LT(p.true_residual(x), 1.0001e-8 * p.b.norm());
  EXPECT_EQ(r.iterations, applications);  // restarts' residual products counted
  // A budget too small for the tolerance: stops at it, not converged, and the residual did fall.
  applications = 0;
  const KrylovResult s = gmres(p.ops(&applications), p.rhs(), x, {6, 9, 1e-12});
  EXPECT_FALSE(s.converged);
  EXPECT_EQ(s.iterations, 9);
  EXPECT_LT(p.true_residual(x), 0.5 * p.b.norm());
  // A zero right-hand side is solved by x = 0 at once.
  const KrylovResult z = gmres(p.ops(&applications), std::vector<double>(80, 0.0), x, {6, 9, 1e-3});
  EXPECT_TRUE(z.converged);
  EXPECT_EQ(z.iterations, 0);
}

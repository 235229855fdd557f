#include "freeflight/flow/krylov.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace freeflight::flow {
namespace {

void axpy(double a, const std::vector<double>& x, std::vector<double>& y) {
  for (std::size_t i = 0; i < y.size(); ++i) y[i] += a * x[i];
}

/// One Givens rotation (c, s) that zeroes b in (a, b).
struct Givens {
  double c = 1.0, s = 0.0;
  static Givens zeroing(double a, double b) {
    const double r = std::hypot(a, b);
    return r > 0 ? Givens{a / r, b / r} : Givens{};
  }
  void apply(double& a, double& b) const {
    const double t = c * a + s * b;
    b = -s * a + c * b;
    a = t;
  }
};

/// The Arnoldi basis of one GMRES cycle with its Hessenberg matrix, turned to upper-triangular form
/// column by column (h[i][j]: row i, column j) and the rotated right-hand side g.
struct Cycle {
  std::vector<std::vector<double>> v, h;
  std::vector<Givens> rot;
  std::vector<double> g;

  explicit Cycle(int m) : v(static_cast<std::size_t>(m) + 1), h(static_cast<std::size_t>(m) + 1, std::vector<double>(m, 0.0)),
                          rot(m), g(static_cast<std::size_t>(m) + 1, 0.0) {}

  /// Column j from w = A M^-1 v_j: Gram-Schmidt (modified) against v_0..v_j, then the rotations.
  /// Returns the residual norm estimate |g_{j+1}|.
  double add_column(int j, std::vector<double>& w, const KrylovOperators& ops) {
    for (int i = 0; i <= j; ++i) {
      h[i][j] = ops.dot(w, v[i]);
      axpy(-h[i][j], v[i], w);
    }
    const double next = std::sqrt(std::max(ops.dot(w, w), 0.0));
    h[j + 1][j] = next;
    if (next > 0) {
      v[j + 1] = w;
      for (double& e : v[j + 1]) e /= next;
    }
    for (int i = 0; i < j; ++i) rot[i].apply(h[i][j], h[i + 1][j]);
    rot[j] = Givens::zeroing(h[j][j], h[j + 1][j]);
    rot[j].apply(h[j][j], h[j + 1][j]);
    rot[j].apply(g[j], g[j + 1]);
    return std::abs(g[j + 1]);
  }

  /// The combination u = sum y_i v_i, y from the first `cols` columns (back substitution).
  std::vector<double> combination(int cols) const {
    std::vector<double> y(cols, 0.0);
    for (int i = cols - 1; i >= 0; --i) {
      double s = g[i];
      for (int k = i + 1; k < cols; ++k) s -= h[i][k] * y[k];
      y[i] = h[i][i] != 0 ? s / h[i][i] : 0.0;
    }
    std::vector<double> u(v[0].size(), 0.0);
    for (int i = 0; i < cols; ++i) axpy(y[i], v[i], u);
    return u;
  }
};

}  // namespace

KrylovResult gmres(const KrylovOperators& ops, const std::vector<double>& b, std::vector<double>& x,
                   const KrylovParams& params) {
  if (params.restart < 1 || params.max_iterations < 1) throw std::invalid_argument("gmres: restart and max_iterations >= 1");
  KrylovResult out;
  x.assign(b.size(), 0.0);
  out.initial_norm = std::sqrt(std::max(ops.dot(b, b), 0.0));
  out.final_norm = out.initial_norm;
  const double target = params.relative_tolerance * out.initial_norm;
  if (out.initial_norm == 0.0) {
    out.converged = true;
    return out;
  }
  std::vector<double> r = b, z, w;
  while (out.iterations < params.max_iterations) {
    if (out.iterations > 0) {  // a restart: the true residual of the current x
      ops.apply(x, w);
      ++out.iterations;
      for (std::size_t i = 0; i < r.size(); ++i) r[i] = b[i] - w[i];
      if (out.iterations >= params.max_iterations) break;
    }
    const double beta = std::sqrt(std::max(ops.dot(r, r), 0.0));
    out.final_norm = beta;
    if (beta <= target) break;
    Cycle cyc(params.restart);
    cyc.v[0] = r;
    for (double& e : cyc.v[0]) e /= beta;
    cyc.g[0] = beta;
    int cols = 0;
    while (cols < params.restart && out.iterations < params.max_iterations) {
      ops.precondition(cyc.v[cols], z);
      ops.apply(z, w);
      ++out.iterations;
      out.final_norm = cyc.add_column(cols, w, ops);
      ++cols;
      if (out.final_norm <= target || cyc.h[cols][cols - 1] == 0.0) break;
    }
    ops.precondition(cyc.combination(cols), z);
    axpy(1.0, z, x);
    if (out.final_norm <= target) break;
  }
  out.converged = out.final_norm <= target;
  return out;
}

}  // namespace freeflight::flow

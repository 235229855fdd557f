// flow.wall_normal_lines: LU-SGS sweeps whose grid lines normal to a wall are solved whole. The point
// sweeps (lusgs.cpp) invert the scalar diagonal D at each point; next to a wall, where the cells are
// thin in the wall-normal direction, that direction's coupling is nearly as large as D and the point
// sweeps pass the wall-normal modes on slowly. Here the operator of the sweeps' own splitting,
// D dq_p - A+_{p-1} dq_{p-1} + A-_{p+1} dq_{p+1} summed over the three directions, is split into the
// block-tridiagonal part along the lines (D_L) and the rest (L + U, the two other directions), and
// the sub-iteration is the symmetric line Gauss-Seidel (D_L + L) D_L^-1 (D_L + U) dq = r:
//   forward, lines in increasing order:  D_L dq*_line = r - L dq*
//   backward, in decreasing order:       dq_line = dq*_line - D_L^-1 U dq.
// D_L is factored once per sub-iteration (block Thomas algorithm, 4x4 blocks), as the point sweeps'
// diagonal is. A point that is not solved has a zero inverse pivot, so its update is zero and it cuts
// the line; its neighbours' couplings to it meet a zero update.
#include <Eigen/Dense>
#include <cstddef>

#include "freeflight/flow/solver.hpp"
#include "kernels.hpp"

namespace freeflight::flow {
namespace {

using kernels::neighbour_term;
using kernels::Q;
using kernels::TermInputs;
using M4 = Eigen::Matrix4d;
using V4 = Eigen::Vector4d;

/// neighbour_term as a matrix: (A(q_n) + sign rho_n I) / 2 + sign nu_n I on the momentum.
M4 split_jacobian(const TermInputs& t, std::size_t n, double sign) {
  const double kx = t.kx[n], ky = t.ky[n], kz = t.kz[n], u = t.u[n], v = t.v[n], w = t.w[n];
  const double U = kx * u + ky * v + kz * w + t.kt[n], rs = sign * t.rho[n], rv = sign * t.visc[n];
  const double b = 0.5 * t.beta;
  M4 m;
  m << 0.5 * rs, b * kx, b * ky, b * kz,                                   //
      0.5 * kx, 0.5 * (U + u * kx + rs) + rv, 0.5 * u * ky, 0.5 * u * kz,  //
      0.5 * ky, 0.5 * v * kx, 0.5 * (U + v * ky + rs) + rv, 0.5 * v * kz,  //
      0.5 * kz, 0.5 * w * kx, 0.5 * w * ky, 0.5 * (U + w * kz + rs) + rv;
  return m;
}

V4 as_vector(const Q& q) { return {q.p, q.u, q.v, q.w}; }

/// The lines of a block along direction d: their length and stride, and the two other directions
/// (e1 the faster) with their counts and strides.
struct LineGeometry {
  int length = 0, n1 = 0, n2 = 0;
  int e1 = 0, e2 = 0;
  std::ptrdiff_t step = 0, s1 = 0, s2 = 0;
};

LineGeometry line_geometry(const grid::Block& b, int d) {
  const grid::Dims n = b.dims();
  const int count[3] = {n.ni, n.nj, n.nk};
  const std::ptrdiff_t stride[3] = {1, b.ext_i(), b.ext_i() * b.ext_j()};
  LineGeometry g;
  g.e1 = d == 0 ? 1 : 0;
  g.e2 = d == 2 ? 1 : 2;
  g.length = count[d], g.step = stride[d];
  g.n1 = count[g.e1], g.s1 = stride[g.e1];
  g.n2 = count[g.e2], g.s2 = stride[g.e2];
  return g;
}

}  // namespace

void BlockSolver::factor_lines() {
  const LineGeometry g = line_geometry(m_block, m_line_dir);
  const int d = m_line_dir;
  const TermInputs t{m_S[d][0].data(), m_S[d][1].data(), m_S[d][2].data(), m_kt[d].data(),    m_q[1].data(),
                     m_q[2].data(),    m_q[3].data(),    m_work_rho[d].data(), m_visc[d].data(), m_p.beta};
  m_line_sinv.resize(m_block.size());
  const std::size_t origin = m_block.index(0, 0, 0);
  for (int b = 0; b < g.n2; ++b)
    for (int a = 0; a < g.n1; ++a) {
      const std::size_t p0 = origin + a * g.s1 + b * g.s2;
      M4 G = M4::Zero();  // S^-1 C of the previous point on the line
      for (int m = 0; m < g.length; ++m) {
        const std::size_t p = p0 + m * g.step;
        Eigen::Map<M4> Sinv(m_line_sinv[p].data());
        if (!m_work_solved[p]) {
          Sinv.setZero(), G.setZero();
          continue;
        }
        // S = D - A G with A = -A+ of the point before; then G = S^-1 C with C = A- of the point after.
        M4 S = m > 0 ? M4(split_jacobian(t, p - g.step, 1.0) * G) : M4::Zero();
        S(0, 0) += 1.0 / m_work_diag_p[p];
        for (int c = 1; c < 4; ++c) S(c, c) += 1.0 / m_work_diag_u[p];
        Sinv = S.inverse();
        G = m + 1 < g.length ? M4(Sinv * split_jacobian(t, p + g.step, -1.0)) : M4::Zero();
      }
    }
}

void BlockSolver::line_sweeps(const std::array<std::vector<double>, 4>& rhs, double rhs_sign) {
  const LineGeometry g = line_geometry(m_block, m_line_dir);
  TermInputs t[3];
  for (int d = 0; d < 3; ++d)
    t[d] = {m_S[d][0].data(), m_S[d][1].data(), m_S[d][2].data(), m_kt[d].data(),    m_q[1].data(),
            m_q[2].data(),    m_q[3].data(),    m_work_rho[d].data(), m_visc[d].data(), m_p.beta};
  const TermInputs &t1 = t[g.e1], &t2 = t[g.e2];
  double* dq[4] = {m_dq[0].data(), m_dq[1].data(), m_dq[2].data(), m_dq[3].data()};
  auto dq_at = [&](std::size_t p) { return Q{dq[0][p], dq[1][p], dq[2][p], dq[3][p]}; };
  std::vector<V4> r(static_cast<std::size_t>(g.length));
  // D_L x = r along the line from p0, in place (x zero where the point is not solved): the block Thomas
  // algorithm with the couplings applied as the point sweeps apply them (A y = -A+ y, G x = S^-1 A- x).
  const TermInputs& tl = t[m_line_dir];
  auto solve = [&](std::size_t p0) {
    V4 y = V4::Zero();
    for (int m = 0; m < g.length; ++m) {
      const std::size_t p = p0 + m * g.step;
      const V4 lower = m > 0 ? as_vector(neighbour_term(tl, p - g.step, 1.0, Q{y[0], y[1], y[2], y[3]})) : V4::Zero();
      y = Eigen::Map<const M4>(m_line_sinv[p].data()) * (r[m] + lower);
      r[m] = y;
    }
    for (int m = g.length - 2; m >= 0; --m) {
      const std::size_t p = p0 + m * g.step;
      const V4& x = r[m + 1];
      r[m] -= Eigen::Map<const M4>(m_line_sinv[p].data()) *
              as_vector(neighbour_term(tl, p + g.step, -1.0, Q{x[0], x[1], x[2], x[3]}));
    }
  };
  const std::size_t origin = m_block.index(0, 0, 0);
  // Forward: the lower neighbours across the lines are this sweep's.
  for (int b = 0; b < g.n2; ++b)
    for (int a = 0; a < g.n1; ++a) {
      const std::size_t p0 = origin + a * g.s1 + b * g.s2;
      for (int m = 0; m < g.length; ++m) {
        const std::size_t p = p0 + m * g.step;
        if (!m_work_solved[p]) {
          r[m].setZero();
          continue;
        }
        const V4 q{rhs_sign * rhs[0][p], rhs_sign * rhs[1][p], rhs_sign * rhs[2][p], rhs_sign * rhs[3][p]};
        r[m] = q + as_vector(neighbour_term(t1, p - g.s1, 1.0, dq_at(p - g.s1))) +
               as_vector(neighbour_term(t2, p - g.s2, 1.0, dq_at(p - g.s2)));
      }
      solve(p0);
      for (int m = 0; m < g.length; ++m)
        for (int c = 0; c < 4; ++c) dq[c][p0 + m * g.step] = r[m][c];
    }
  // Backward: the upper neighbours' final updates.
  for (int b = g.n2 - 1; b >= 0; --b)
    for (int a = g.n1 - 1; a >= 0; --a) {
      const std::size_t p0 = origin + a * g.s1 + b * g.s2;
      for (int m = 0; m < g.length; ++m) {
        const std::size_t p = p0 + m * g.step;
        r[m] = m_work_solved[p] ? V4(as_vector(neighbour_term(t1, p + g.s1, -1.0, dq_at(p + g.s1))) +
                                     as_vector(neighbour_term(t2, p + g.s2, -1.0, dq_at(p + g.s2))))
                                : V4::Zero();
      }
      solve(p0);
      for (int m = 0; m < g.length; ++m)
        for (int c = 0; c < 4; ++c) dq[c][p0 + m * g.step] -= r[m][c];
    }
}

}  // namespace freeflight::flow

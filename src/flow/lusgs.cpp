// The LU-SGS sweeps (method.md A.5) with local pseudo-time steps, as the sub-iteration's update and as
// the Newton-Krylov preconditioner. A sweep is a triangular solve: each point's update needs its three
// lower (forward) or upper (backward) neighbours' updates. The neighbours across rows and planes are
// done before a row starts, so their terms are computed for the whole row by one vectorisable loop;
// only the term along the row (i - 1 or i + 1) is left to the sequential loop. Points that are not
// solved hold a zero update, whose neighbour term is zero: no tests in the loops.
#include <algorithm>
#include <cstddef>

#include "freeflight/flow/solver.hpp"
#include "kernels.hpp"

namespace freeflight::flow {
using kernels::neighbour_term;
using kernels::Q;
using kernels::TermInputs;

FREEFLIGHT_HOT_LOOPS void BlockSolver::prepare_preconditioner() {
  const double beta = m_p.beta, omega = m_p.lusgs_relaxation, cfl = m_p.cfl;
  const double time_coef = m_dt > 0 ? (m_levels >= 2 ? 1.5 : 1.0) / m_dt : 0.0;
  const std::size_t N = m_block.size();
  // Work arrays kept between calls (allocating them every sweep cost more than the sweep); every entry
  // is overwritten below.
  for (auto& r : m_work_rho) r.resize(N);
  m_work_rho_sum.resize(N), m_work_diag_p.resize(N), m_work_diag_u.resize(N), m_work_solved.resize(N);
  const double *u = m_q[1].data(), *v = m_q[2].data(), *w = m_q[3].data(), *vol = m_vol.data(), *rho_v = m_visc_sum.data();
  double *rho_sum = m_work_rho_sum.data(), *diag_p = m_work_diag_p.data(), *diag_u = m_work_diag_u.data();
  for (int d = 0; d < 3; ++d) {
    const double *kx = m_S[d][0].data(), *ky = m_S[d][1].data(), *kz = m_S[d][2].data(), *kt = m_kt[d].data();
    double* rho = m_work_rho[d].data();
    // Everything is computed at every point, then selected: the loops have no branches to vectorise
    // around (a point of zero volume, outside the grid, takes zeros).
#pragma GCC ivdep
    for (std::size_t p = 0; p < N; ++p) {
      const double r = omega * kernels::spectral_radius(u[p], v[p], w[p], kx[p], ky[p], kz[p], kt[p], beta);
      rho[p] = vol[p] > 0 ? r : 0.0;
    }
    if (d == 0) {
      std::copy(rho, rho + N, rho_sum);
    } else {
#pragma GCC ivdep
      for (std::size_t p = 0; p < N; ++p) rho_sum[p] += rho[p];
    }
  }
  // D = V/dtau + I_m V c/dt + sum(rho) (+ 2 rho_v on momentum); dtau = CFL V / sum(rho + 2 rho_v).
#pragma GCC ivdep
  for (std::size_t p = 0; p < N; ++p) {
    const double inv_dtau = (rho_sum[p] + rho_v[p]) / cfl;
    const double dp = 1.0 / (inv_dtau + rho_sum[p]), du = 1.0 / (inv_dtau + rho_sum[p] + rho_v[p] + time_coef * vol[p]);
    diag_p[p] = vol[p] > 0 ? dp : 0.0;
    diag_u[p] = vol[p] > 0 ? du : 0.0;
  }
  for (std::size_t p = 0; p < N; ++p) m_work_solved[p] = solved(p) ? 1 : 0;
  if (m_line_dir >= 0) factor_lines();
}

FREEFLIGHT_HOT_LOOPS void BlockSolver::sweeps(const std::array<std::vector<double>, 4>& rhs_in, double rhs_sign) {
  if (m_line_dir >= 0) {
    line_sweeps(rhs_in, rhs_sign);
    return;
  }
  const grid::Dims n = m_block.dims();
  const std::ptrdiff_t sj = m_block.ext_i(), sk = sj * m_block.ext_j();
  TermInputs t[3];
  for (int d = 0; d < 3; ++d)
    t[d] = {m_S[d][0].data(), m_S[d][1].data(), m_S[d][2].data(), m_kt[d].data(), m_q[1].data(), m_q[2].data(),
            m_q[3].data(),    m_work_rho[d].data(), m_visc[d].data(), m_p.beta};
  double* dq[4] = {m_dq[0].data(), m_dq[1].data(), m_dq[2].data(), m_dq[3].data()};
  const double* rhs[4] = {rhs_in[0].data(), rhs_in[1].data(), rhs_in[2].data(), rhs_in[3].data()};
  const double *diag_p = m_work_diag_p.data(), *diag_u = m_work_diag_u.data();
  const std::int8_t* solved = m_work_solved.data();
  for (auto& a : m_work_terms) a.resize(static_cast<std::size_t>(n.ni));
  double* T[8];
  for (int c = 0; c < 8; ++c) T[c] = m_work_terms[c].data();
  auto dq_at = [&](std::size_t p) { return Q{dq[0][p], dq[1][p], dq[2][p], dq[3][p]}; };
  // The terms of the neighbours across the row (j -+ 1) and the plane (k -+ 1), for the row at p (inlined:
  // a lambda of its own would be compiled for the baseline only, outside the AVX2 clone).
  auto cross_terms = [&](std::size_t p, double sign) __attribute__((always_inline)) {
    const std::ptrdiff_t oj = sign > 0 ? -sj : sj, ok = sign > 0 ? -sk : sk;
#pragma GCC ivdep
    for (int i = 0; i < n.ni; ++i) {
      const Q a = neighbour_term(t[1], p + i + oj, sign, dq_at(p + i + oj));
      const Q b = neighbour_term(t[2], p + i + ok, sign, dq_at(p + i + ok));
      T[0][i] = a.p, T[1][i] = a.u, T[2][i] = a.v, T[3][i] = a.w;
      T[4][i] = b.p, T[5][i] = b.u, T[6][i] = b.v, T[7][i] = b.w;
    }
  };
  // Forward sweep: dq = D^-1 (rhs + sum of the lower neighbours' terms), in the order i, j, k.
  for (int k = 0; k < n.nk; ++k)
    for (int j = 0; j < n.nj; ++j) {
      const std::size_t p0 = m_block.index(0, j, k);
      cross_terms(p0, 1.0);
      for (int i = 0; i < n.ni; ++i) {
        const std::size_t p = p0 + i;
        if (!solved[p]) {
          for (int c = 0; c < 4; ++c) dq[c][p] = 0.0;
          continue;
        }
        const Q a = neighbour_term(t[0], p - 1, 1.0, dq_at(p - 1));
        const double r[4] = {rhs_sign * rhs[0][p] + a.p, rhs_sign * rhs[1][p] + a.u, rhs_sign * rhs[2][p] + a.v,
                             rhs_sign * rhs[3][p] + a.w};
        dq[0][p] = ((r[0] + T[0][i]) + T[4][i]) * diag_p[p];
        for (int c = 1; c < 4; ++c) dq[c][p] = ((r[c] + T[c][i]) + T[4 + c][i]) * diag_u[p];
      }
    }
  // Backward sweep: dq -= D^-1 (the upper neighbours' terms), in the reverse order.
  for (int k = n.nk - 1; k >= 0; --k)
    for (int j = n.nj - 1; j >= 0; --j) {
      const std::size_t p0 = m_block.index(0, j, k);
      cross_terms(p0, -1.0);
      for (int i = n.ni - 1; i >= 0; --i) {
        const std::size_t p = p0 + i;
        if (!solved[p]) continue;
        const Q a = neighbour_term(t[0], p + 1, -1.0, dq_at(p + 1));
        dq[0][p] -= ((a.p + T[0][i]) + T[4][i]) * diag_p[p];
        dq[1][p] -= ((a.u + T[1][i]) + T[5][i]) * diag_u[p];
        dq[2][p] -= ((a.v + T[2][i]) + T[6][i]) * diag_u[p];
        dq[3][p] -= ((a.w + T[3][i]) + T[7][i]) * diag_u[p];
      }
    }
}

FREEFLIGHT_HOT_LOOPS void BlockSolver::lusgs() {
  prepare_preconditioner();
  sweeps(m_res, -1.0);  // -1.0 * r is -r exactly
  for (std::size_t p = 0; p < m_block.size(); ++p) {
    if (!m_work_solved[p]) continue;
    for (int c = 0; c < 4; ++c) m_q[c][p] += m_dq[c][p];
  }
}

}  // namespace freeflight::flow

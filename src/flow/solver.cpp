#include "freeflight/flow/solver.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "freeflight/core/error.hpp"

namespace freeflight::flow {
namespace {

/// Sign of the metric S_d (and of the grid term of direction d) of an axis ghost relative to its
/// source point: the terms with one eta difference change sign (S_xi, S_zeta; and 1/J, -1).
constexpr double kAxisSign[3] = {-1.0, 1.0, -1.0};

constexpr int kStep[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
/// A residual this many times its first value in a step (or a steady run) is a blow-up.
constexpr double kBlowUp = 1e8;

}  // namespace

void BlockSolver::fill_ghost_band(std::vector<double>& a) const {
  // Values two nested differences cannot reach: from the periodic partner or the nearest real point;
  // next to a neighbouring rank (kHalo) the cut-out block already holds the neighbour's real values.
  const grid::Dims n = m_block.dims();
  const int g = m_block.ghosts(), ext[3] = {n.ni, n.nj, n.nk};
  for (int d = 0; d < 3; ++d)
    for (int k = -g; k < n.nk + g; ++k)
      for (int j = -g; j < n.nj + g; ++j)
        for (int i = -g; i < n.ni + g; ++i) {
          int idx[3] = {i, j, k};
          const int c = idx[d];
          if (c >= 0 && c < ext[d]) continue;
          if (m_faces[2 * d + (c < 0 ? 0 : 1)].type == BcType::kHalo) continue;
          int src[3] = {i, j, k};
          src[d] = m_periodic[d] ? (c < 0 ? c + ext[d] - 1 : c - ext[d] + 1) : (c < 0 ? 0 : ext[d] - 1);
          a[m_block.index(i, j, k)] = a[m_block.index(src[0], src[1], src[2])];
        }
}

void BlockSolver::mirror_axis_ghosts(std::vector<double>& a, double sign) const {
  const grid::Dims n = m_block.dims();
  const int g = m_block.ghosts(), P = n.ni - 1, h = P / 2;
  for (int f = 2; f < 4; ++f) {
    if (m_faces[f].type != BcType::kAxis) continue;
    const bool high = f == 3;
    for (int k = -g; k < n.nk + g; ++k)
      for (int i = -g; i < n.ni + g; ++i)
        for (int m = 1; m <= g; ++m) {
          const int src_i = (((i + h) % P) + P) % P;
          const int gj = high ? n.nj - 1 + m : -m, sj = high ? n.nj - m : m - 1;
          a[m_block.index(i, gj, k)] = sign * a[m_block.index(src_i, sj, k)];
        }
  }
}

void BlockSolver::set_motion(const RigidMotion& m) {
  if (!m_owns_block) {
    throw std::logic_error("BlockSolver::set_motion on a shared block: move the block, then call update_geometry()");
  }
  m_shared->move(m);
  update_geometry();
}

void BlockSolver::update_geometry() {
  const RigidMotion& m = m_block.motion();
  const std::size_t N = m_block.size();
  const grid::Dims n = m_block.dims();
  const int g = m_block.ghosts();
  // The block's area vectors where it is now, with the ghost band filled as at construction.
  const std::array<const std::array<std::vector<double>, 3>*, 3> Sb = {
      &m_block.metrics().s_xi, &m_block.metrics().s_eta, &m_block.metrics().s_zeta};
  for (int d = 0; d < 3; ++d) {
    m_S[d] = *Sb[d];
    for (auto& a : m_S[d]) fill_ghost_band(a);
  }
  for (int d = 0; d < 3; ++d)
    for (auto& a : m_S[d]) mirror_axis_ghosts(a, kAxisSign[d]);
  // T_d ~ r x S_d in the conservative form, from the current coordinates relative to p.
  std::array<std::vector<double>, 3> r;
  std::vector<double> r2(N);
  for (int c = 0; c < 3; ++c) r[c].assign(N, 0.0);
  for (std::size_t q = 0; q < N; ++q) {
    r[0][q] = m_block.x()[q] - m.p.x(), r[1][q] = m_block.y()[q] - m.p.y(), r[2][q] = m_block.z()[q] - m.p.z();
    r2[q] = r[0][q] * r[0][q] + r[1][q] * r[1][q] + r[2][q] * r[2][q];
  }
  auto in_band = [&](int i, int j, int k, int margin) {
    return i >= -g + margin && i < n.ni + g - margin && j >= -g + margin && j < n.nj + g - margin &&
           k >= -g + margin && k < n.nk + g - margin;
  };
  std::array<std::array<std::vector<double>, 3>, 3> w;  // w[dir][c] = r^2 delta_dir r_c
  for (int d = 0; d < 3; ++d)
    for (int c = 0; c < 3; ++c) {
      w[d][c].assign(N, 0.0);
      for (int k = -g; k < n.nk + g; ++k)
        for (int j = -g; j < n.nj + g; ++j)
          for (int i = -g; i < n.ni + g; ++i) {
            if (!in_band(i, j, k, 1)) continue;
            const std::size_t q = m_block.index(i, j, k);
            w[d][c][q] = r2[q] * grid::central_difference(m_block, r[c], d, i, j, k);
          }
    }
  for (int d = 0; d < 3; ++d) {
    const int d1 = (d + 1) % 3, d2 = (d + 2) % 3;
    m_kt[d].assign(N, 0.0);
    for (int k = -g; k < n.nk + g; ++k)
      for (int j = -g; j < n.nj + g; ++j)
        for (int i = -g; i < n.ni + g; ++i) {
          if (!in_band(i, j, k, 2)) continue;
          const std::size_t q = m_block.index(i, j, k);
          Vec3 T;
          for (int c = 0; c < 3; ++c) {
            T[c] = 0.5 * (grid::central_difference(m_block, w[d1][c], d2, i, j, k) -
                          grid::central_difference(m_block, w[d2][c], d1, i, j, k));
          }
          const Vec3 S(m_S[d][0][q], m_S[d][1][q], m_S[d][2][q]);
          m_kt[d][q] = -m.v.dot(S) - m.w.dot(T);
        }
    fill_ghost_band(m_kt[d]);
    mirror_axis_ghosts(m_kt[d], kAxisSign[d]);
  }
  // A part of a decomposed block takes the grid terms of its halo ghosts from its neighbours, whose
  // real points hold what a one-rank run computes there.
  if (m_coupling.exchange) m_coupling.exchange({&m_kt[0], &m_kt[1], &m_kt[2]});
  // Face area vectors follow the rotation; the viscous coefficients are invariant.
  update_face_area_vectors();
  update_viscous_radii();
}

void BlockSolver::update_viscous_radii() {
  const std::size_t N = m_block.size();
  m_visc_sum.assign(N, 0.0);
  for (int d = 0; d < 3; ++d) m_visc[d].assign(N, 0.0);
  const std::ptrdiff_t stride[3] = {1, m_block.ext_i(), static_cast<std::ptrdiff_t>(m_block.ext_i()) * m_block.ext_j()};
  for (std::size_t p = 0; p < N; ++p) {
    if (m_vol[p] <= 0) continue;
    for (int d = 0; d < 3; ++d) {
      const Vec3 k(m_S[d][0][p], m_S[d][1][p], m_S[d][2][p]);
      // The point's radius, and at least the mean of its two faces' coefficients in d, which the residual
      // uses (flow.viscous_volume: face can make a skewed wall cell's face coefficient several times the
      // point's): the implicit operator stays as dominant as the residual's viscous part.
      double r = m_p.nu * k.squaredNorm() / m_vol[p];
      const std::ptrdiff_t q = static_cast<std::ptrdiff_t>(p) - stride[d];
      if (!m_face_g[d][d].empty() && q >= 0)
        r = std::max(r, 0.5 * (m_face_g[d][d][static_cast<std::size_t>(q)] + m_face_g[d][d][p]));
      m_visc[d][p] = r;
      m_visc_sum[p] += 2.0 * m_visc[d][p];
    }
  }
}

void BlockSolver::update_face_area_vectors() {
  const grid::Dims n = m_block.dims();
  const int g = m_block.ghosts();
  for (int d = 0; d < 3; ++d) {
    const int* sd = kStep[d];
    for (auto& a : m_face_S[d]) a.resize(m_block.size());
    m_face_kt[d].resize(m_block.size());
    for (int k = -g; k < n.nk + g; ++k)
      for (int j = -g; j < n.nj + g; ++j)
        for (int i = -g; i < n.ni + g; ++i) {
          if (!m_block.contains(i + sd[0], j + sd[1], k + sd[2])) continue;
          const std::size_t p0 = m_block.index(i, j, k), p1 = m_block.index(i + sd[0], j + sd[1], k + sd[2]);
          for (int c = 0; c < 3; ++c) m_face_S[d][c][p0] = 0.5 * (m_S[d][c][p0] + m_S[d][c][p1]);
          m_face_kt[d][p0] = 0.5 * (m_kt[d][p0] + m_kt[d][p1]);
        }
  }
}

std::optional<std::array<int, 3>> BlockSolver::pressure_reference(const grid::Dims& n,
                                                                  const std::array<FaceBc, 6>& faces) {
  for (const auto& f : faces)
    if (f.type == BcType::kFarfield || f.type == BcType::kOutlet || f.type == BcType::kOverset) return std::nullopt;
  const int ext[3] = {n.ni, n.nj, n.nk};
  for (int f = 0; f < 6; ++f) {
    if (faces[f].type == BcType::kPeriodic) continue;
    const int d = f / 2;
    std::array<int, 3> idx{n.ni / 2, n.nj / 2, n.nk / 2};
    idx[d] = f % 2 == 0 ? 0 : ext[d] - 1;
    for (int e = 0; e < 3; ++e)
      if (faces[2 * e].type == BcType::kPeriodic) idx[e] = 0;
    return idx;
  }
  return std::nullopt;
}

void BlockSolver::exchange_q() {
  if (!m_coupling.exchange) return;
  m_coupling.exchange({&m_q[0], &m_q[1], &m_q[2], &m_q[3]});
}

BlockSolver::BlockSolver(const grid::Block& block, const std::array<FaceBc, 6>& faces, const FlowParams& params,
                         Coupling coupling)
    : BlockSolver(std::make_shared<grid::Block>(block), faces, params, std::move(coupling)) {
  m_owns_block = true;
}

BlockSolver::BlockSolver(std::shared_ptr<grid::Block> block, const std::array<FaceBc, 6>& faces,
                         const FlowParams& params, Coupling coupling)
    : m_shared(std::move(block)), m_block(*m_shared), m_faces(faces), m_p(params), m_coupling(std::move(coupling)) {
  if (m_block.ghosts() < 2) throw core::InputError("the flow solver needs at least 2 ghost layers");
  const std::size_t N = m_block.size();
  for (auto* set : {&m_q, &m_qn, &m_qnm1, &m_res, &m_dq})
    for (auto& a : *set) a.assign(N, 0.0);
  m_vol = m_block.metrics().volume;
  const std::array<const std::array<std::vector<double>, 3>*, 3> S = {
      &m_block.metrics().s_xi, &m_block.metrics().s_eta, &m_block.metrics().s_zeta};
  for (int d = 0; d < 3; ++d) {
    m_S[d] = *S[d];
    m_kt[d].assign(N, 0.0);  // fixed grids: x_t = 0
    m_periodic[d] = faces[2 * d].type == BcType::kPeriodic;
    if (m_periodic[d] != (faces[2 * d + 1].type == BcType::kPeriodic)) {
      throw core::InputError(fmt::format("block '{}': a periodic face needs a periodic opposite face", m_block.name()));
    }
  }
  // Metrics exist on the real points (two nested differences); the ghost band takes the values of
  // its periodic partner or of the nearest real point, so face fluxes next to boundaries have metrics.
  const grid::Dims n = m_block.dims();
  const int g = m_block.ghosts(), ext[3] = {n.ni, n.nj, n.nk};
  for (int f = 0; f < 6; ++f) {
    if (faces[f].type != BcType::kAxis) continue;
    if (f / 2 != 1 || !m_periodic[0] || n.ni % 2 == 0) {
      throw core::InputError(fmt::format("block '{}': an axis face must be jmin or jmax of a block periodic in i with an "
                                         "odd number of points in i (the seam stored twice)",
                                         m_block.name()));
    }
  }
  if (m_p.wall_normal_lines)
    for (int f = 0; f < 6 && m_line_dir < 0; ++f)
      if (faces[f].type == BcType::kWall) m_line_dir = f / 2;
  auto fill = [this](std::vector<double>& a) { fill_ghost_band(a); };
  fill(m_vol);
  for (auto& dir : m_S)
    for (auto& a : dir) fill(a);
  // Across an axis the ghosts are the real points half a turn round, met with eta reversed: their
  // metrics are those points' with the signs that reversal gives (exact for the discrete metrics, so
  // the metric identity holds at the first row; the face on the axis has zero area).
  mirror_axis_ghosts(m_vol, -1.0);
  for (int d = 0; d < 3; ++d)
    for (auto& a : m_S[d]) mirror_axis_ghosts(a, kAxisSign[d]);
  // Face metrics between p and p + e_d, stored at p: the mean area vector and the viscous
  // coefficients nu S_d.S_e / V (invariant under rigid motion: computed once).
  for (int d = 0; d < 3; ++d) m_face_S[d] = {std::vector<double>(N, 0.0), std::vector<double>(N, 0.0), std::vector<double>(N, 0.0)};
  update_face_area_vectors();
  for (int d = 0; d < 3; ++d) {
    for (auto& a : m_face_g[d]) a.assign(N, 0.0);
    const int* sd = kStep[d];
    for (int k = -g; k < n.nk + g; ++k)
      for (int j = -g; j < n.nj + g; ++j)
        for (int i = -g; i < n.ni + g; ++i) {
          if (!m_block.contains(i + sd[0], j + sd[1], k + sd[2])) continue;
          const std::size_t p0 = m_block.index(i, j, k), p1 = m_block.index(i + sd[0], j + sd[1], k + sd[2]);
          const Vec3 Sd(m_face_S[d][0][p0], m_face_S[d][1][p0], m_face_S[d][2][p0]);
          // The face's own cell: its area vector times the step between the two points (the mean of the
          // points' volumes instead weights the wall's first face wrongly on a stretched grid: flow.viscous_volume).
          const double vol = m_p.viscous_volume_of_points ? 0.5 * (m_vol[p0] + m_vol[p1])
                                                          : Sd.dot(m_block.point(i + sd[0], j + sd[1], k + sd[2]) -
                                                                   m_block.point(i, j, k));
          for (int e = 0; e < 3; ++e) {
            const Vec3 Se = 0.5 * Vec3(m_S[e][0][p0] + m_S[e][0][p1], m_S[e][1][p0] + m_S[e][1][p1], m_S[e][2][p0] + m_S[e][2][p1]);
            const bool on_axis = d == 1 && ((j == -1 && faces[2].type == BcType::kAxis) ||
                                            (j == n.nj - 1 && faces[3].type == BcType::kAxis));
            m_face_g[d][e][p0] = vol > 0 && !on_axis ? m_p.nu * Sd.dot(Se) / vol : 0.0;
          }
        }
  }
  m_iblank.assign(N, kField);
  update_viscous_radii();
  const auto reference = m_coupling.decomposed ? m_coupling.pressure_reference : pressure_reference(n, faces);
  if (reference) m_pressure_reference = m_block.index((*reference)[0], (*reference)[1], (*reference)[2]);
  // Solved points: not on a boundary face (their values come from the condition), except across a
  // periodic seam, where plane 0 is solved and plane n-1 is its copy.
  m_active.assign(N, 0);
  for (int k = 0; k < n.nk; ++k)
    for (int j = 0; j < n.nj; ++j)
      for (int i = 0; i < n.ni; ++i) {
        const int idx[3] = {i, j, k};
        bool on = true;
        for (int d = 0; d < 3; ++d) {
          if (m_periodic[d]) {
            on = on && idx[d] < ext[d] - 1;
          } else {
            // Halo and axis face planes are interior points; the other face planes take the condition.
            auto interior = [](BcType t) { return t == BcType::kHalo || t == BcType::kAxis; };
            const bool lo_halo = interior(faces[2 * d].type), hi_halo = interior(faces[2 * d + 1].type);
            on = on && (idx[d] > 0 || lo_halo) && (idx[d] < ext[d] - 1 || hi_halo);
          }
        }
        m_active[m_block.index(i, j, k)] = on ? 1 : 0;
      }
}

void BlockSolver::set_point(int i, int j, int k, const State& q) {
  const std::size_t n = m_block.index(i, j, k);
  for (int c = 0; c < 4; ++c) m_q[c][n] = q[c];
}

void BlockSolver::set_point_all_levels(int i, int j, int k, const State& q) {
  const std::size_t n = m_block.index(i, j, k);
  for (int c = 0; c < 4; ++c) m_q[c][n] = m_qn[c][n] = m_qnm1[c][n] = q[c];
}

void BlockSolver::exchange_q_and_fringes() {
  exchange_q();
  if (m_coupling.fringe) m_coupling.fringe(*this);
}

State BlockSolver::q(int i, int j, int k) const {
  const std::size_t n = m_block.index(i, j, k);
  return State(m_q[0][n], m_q[1][n], m_q[2][n], m_q[3][n]);
}

void BlockSolver::initialize(const State& q0, double t) {
  for (int c = 0; c < 4; ++c) {
    std::fill(m_q[c].begin(), m_q[c].end(), q0[c]);
    m_qn[c] = m_q[c];
    m_qnm1[c] = m_q[c];
  }
  m_t = t;
  m_levels = 1;
  exchange_q_and_fringes();
  apply_bcs(t);
}

void BlockSolver::set_state(const std::function<State(const Vec3&)>& f, double t) {
  for (std::size_t p = 0; p < m_block.size(); ++p) {
    const State q = f(Vec3(m_block.x()[p], m_block.y()[p], m_block.z()[p]));
    for (int c = 0; c < 4; ++c) m_q[c][p] = m_qn[c][p] = m_qnm1[c][p] = q[c];
  }
  m_t = t;
  m_levels = 1;
  exchange_q_and_fringes();
  apply_bcs(t);
}

double BlockSolver::kinetic_energy() const {
  double e = 0.0;
  for (std::size_t p = 0; p < m_block.size(); ++p) {
    if (!m_active[p] || m_iblank[p] != kField) continue;
    e += 0.5 * (m_q[1][p] * m_q[1][p] + m_q[2][p] * m_q[2][p] + m_q[3][p] * m_q[3][p]) * m_vol[p];
  }
  return e;
}

void BlockSolver::apply_bcs(double t) {
  const auto& xt = m_block.velocity();
  const auto& acc = m_block.acceleration();
  const grid::Dims n = m_block.dims();
  const int g = m_block.ghosts(), ext[3] = {n.ni, n.nj, n.nk};
  auto at = [&](int d, int layer, int a, int b) {  // point on plane `layer` along d, (a, b) along the others
    int idx[3];
    idx[d] = layer;
    idx[(d + 1) % 3] = a;
    idx[(d + 2) % 3] = b;
    return m_block.index(idx[0], idx[1], idx[2]);
  };
  // Periodic seams first, then the other faces; stationary walls last so that they own shared edges
  // (the cavity's lid corners belong to the side walls).
  std::vector<int> order;
  for (int f = 0; f < 6; ++f)
    if (m_faces[f].type == BcType::kPeriodic) order.push_back(f);
  for (int f = 0; f < 6; ++f) {
    const auto& b = m_faces[f];
    if (b.type == BcType::kHalo) continue;  // filled by the exchange
    if (b.type != BcType::kPeriodic && !(b.type == BcType::kWall && b.velocity.squaredNorm() == 0)) order.push_back(f);
  }
  for (int f = 0; f < 6; ++f) {
    const auto& b = m_faces[f];
    if (b.type == BcType::kWall && b.velocity.squaredNorm() == 0) order.push_back(f);
  }
  for (int f : order) {
    const int d = f / 2;
    const bool high = f % 2 == 1;
    const int na = ext[(d + 1) % 3], nb = ext[(d + 2) % 3];
    const FaceBc& bc = m_faces[f];
    if (bc.type == BcType::kAxis) {
      // Ghost row m beyond the face is real row m - 1 half a turn round (the grid line through the axis).
      const int P = n.ni - 1, h = P / 2;
      for (int kk = -g; kk < n.nk + g; ++kk)
        for (int i = -g; i < n.ni + g; ++i)
          for (int m = 1; m <= g; ++m) {
            const int src_i = (((i + h) % P) + P) % P;
            const int gj = high ? n.nj - 1 + m : -m, sj = high ? n.nj - m : m - 1;
            const std::size_t gh = m_block.index(i, gj, kk), src = m_block.index(src_i, sj, kk);
            for (int c = 0; c < 4; ++c) m_q[c][gh] = m_q[c][src];
          }
      continue;
    }
    const double osc = bc.angular_frequency > 0 ? std::cos(bc.angular_frequency * t) : 1.0;
    const Vec3 vel = bc.velocity * osc;
    for (int b = -g; b < nb + g; ++b)
      for (int a = -g; a < na + g; ++a) {
        if (bc.type == BcType::kPeriodic) {
          if (high) continue;  // both faces done together
          const int P = ext[d] - 1;  // period in points (seam stored twice)
          const std::size_t last = at(d, P, a, b), first = at(d, 0, a, b);
          for (int c = 0; c < 4; ++c) m_q[c][last] = m_q[c][first];
          for (int m = 1; m <= g; ++m) {
            const std::size_t lo = at(d, -m, a, b), lo_src = at(d, P - m, a, b);
            const std::size_t hi = at(d, P + m, a, b), hi_src = at(d, m, a, b);
            for (int c = 0; c < 4; ++c) m_q[c][lo] = m_q[c][lo_src], m_q[c][hi] = m_q[c][hi_src];
          }
          continue;
        }
        const int edge = high ? ext[d] - 1 : 0, inward = high ? -1 : 1;
        const std::size_t nb0 = at(d, edge, a, b), nb1 = at(d, edge + inward, a, b), nb2 = at(d, edge + 2 * inward, a, b);
        // Boundary point.
        switch (bc.type) {
          case BcType::kWall: {
            // No slip on a wall moving with the block (plus the face's own velocity).
            m_q[1][nb0] = vel.x(), m_q[2][nb0] = vel.y(), m_q[3][nb0] = vel.z();
            if (!xt[0].empty()) m_q[1][nb0] += xt[0][nb0], m_q[2][nb0] += xt[1][nb0], m_q[3][nb0] += xt[2][nb0];
            if (m_p.wall_pressure == WallPressure::kExtrapolate) {
              // Linear extrapolation from the interior along the grid line (d2p/ds2 = 0): the pressure
              // gradient at the wall is whatever the interior momentum balance gives (acceleration and
              // viscous terms included), so p has no kink at the wall for the dissipation to see.
              m_q[0][nb0] = 2.0 * m_q[0][nb1] - m_q[0][nb2];
              break;
            }
            // dp/ds = -a_wall . s along the grid line leaving the wall (0 on a fixed wall), second order.
            double G = 0.0, ds = 0.0;
            if (m_block.moving() && m_p.wall_pressure == WallPressure::kAcceleration) {
              const Vec3 s_vec(m_block.x()[nb1] - m_block.x()[nb0], m_block.y()[nb1] - m_block.y()[nb0],
                               m_block.z()[nb1] - m_block.z()[nb0]);
              ds = s_vec.norm();
              if (ds > 0) G = -Vec3(acc[0][nb0], acc[1][nb0], acc[2][nb0]).dot(s_vec / ds);
            }
            m_q[0][nb0] = (4.0 * m_q[0][nb1] - m_q[0][nb2] - 2.0 * ds * G) / 3.0;
            break;
          }
          case BcType::kInlet:
            m_q[1][nb0] = vel.x(), m_q[2][nb0] = vel.y(), m_q[3][nb0] = vel.z();
            m_q[0][nb0] = m_q[0][nb1];
            break;
          case BcType::kFarfield:  // the paper: zero-gradient velocity; the pressure held at p_infinity
            for (int c = 1; c < 4; ++c) m_q[c][nb0] = m_q[c][nb1];
            m_q[0][nb0] = bc.pressure;
            break;
          case BcType::kOutlet:
            for (int c = 1; c < 4; ++c) m_q[c][nb0] = m_q[c][nb1];
            m_q[0][nb0] = bc.pressure;
            break;
          case BcType::kSlip: {
            const Vec3 S(m_S[d][0][nb0], m_S[d][1][nb0], m_S[d][2][nb0]);
            const Vec3 nrm = S.norm() > 0 ? S.normalized() : Vec3::UnitX();
            Vec3 u(m_q[1][nb1], m_q[2][nb1], m_q[3][nb1]);
            u -= u.dot(nrm) * nrm;
            m_q[1][nb0] = u.x(), m_q[2][nb0] = u.y(), m_q[3][nb0] = u.z();
            m_q[0][nb0] = m_q[0][nb1];
            break;
          }
          case BcType::kOverset:  // the face plane holds interpolated values
          case BcType::kPeriodic:
          case BcType::kHalo:
          case BcType::kAxis:
            break;
        }
        // Ghost layers: reflect the interior about the boundary value (Dirichlet) or copy (zero gradient).
        for (int m = 1; m <= g; ++m) {
          const std::size_t gh = at(d, edge - m * inward, a, b), in = at(d, edge + m * inward, a, b);
          const bool dirichlet_u = bc.type == BcType::kWall || bc.type == BcType::kInlet;
          const bool dirichlet_p = bc.type == BcType::kFarfield || bc.type == BcType::kOutlet ||
                                   (bc.type == BcType::kWall && m_p.wall_pressure == WallPressure::kExtrapolate);
          for (int c = 1; c < 4; ++c) m_q[c][gh] = dirichlet_u ? 2.0 * m_q[c][nb0] - m_q[c][in] : m_q[c][nb0];
          m_q[0][gh] = dirichlet_p ? 2.0 * m_q[0][nb0] - m_q[0][in] : m_q[0][in];
        }
      }
  }
  // A closed domain (no face that holds the pressure) fixes p at one boundary point: otherwise the
  // discrete continuity fluxes through the boundary half-cells cannot balance exactly and the pressure
  // level drifts forever (the compatibility condition; method.md A.7: "fix p at one point").
  if (m_pressure_reference != static_cast<std::size_t>(-1)) m_q[0][m_pressure_reference] = 0.0;
}

IterationStats BlockSolver::residual_norms() const {
  IterationStats st;
  const grid::Dims n = m_block.dims();
  double sum[4] = {0, 0, 0, 0};
  long long count = 0;
  for (int k = 0; k < n.nk; ++k)
    for (int j = 0; j < n.nj; ++j)
      for (int i = 0; i < n.ni; ++i) {
        const std::size_t p = m_block.index(i, j, k);
        if (!m_active[p] || m_iblank[p] != kField) continue;
        ++count;
        for (int c = 0; c < 4; ++c) {
          const double r = m_res[c][p] / m_vol[p];
          sum[c] += r * r;
        }
        const double div = std::abs(m_res[0][p]) / (m_p.beta * m_vol[p]);
        if (div > st.max_divergence) st.max_divergence = div, st.worst = {i, j, k};
      }
  double sums[5] = {sum[0], sum[1], sum[2], sum[3], static_cast<double>(count)};
  if (m_coupling.sum) m_coupling.sum(sums, 5);
  if (m_coupling.max) m_coupling.max(&st.max_divergence, 1);
  for (int c = 0; c < 4; ++c) st.residual[c] = std::sqrt(sums[c] / std::max(sums[4], 1.0));
  st.points = sums[4];
  return st;
}

IterationStats BlockSolver::iterate() {
  compute_residual();
  add_time_terms();
  const IterationStats st = residual_norms();
  lusgs();
  exchange_q_and_fringes();
  apply_bcs(m_t);
  return st;
}

IterationStats BlockSolver::evaluate(int it, ResidualScale& scale) {
  compute_residual();
  add_time_terms();
  return judged(it, scale, residual_norms());
}

void BlockSolver::keep_base() {
  m_solved.clear();
  for (std::size_t p = 0; p < m_block.size(); ++p)
    if (solved(p)) m_solved.push_back(p);
  m_base = m_q;
}

void BlockSolver::set_from_base(const double* dq, double eps) {
  for (int c = 0; c < 4; ++c) std::copy(m_base[c].begin(), m_base[c].end(), m_q[c].begin());
  if (!dq) return;
  for (std::size_t m = 0; m < m_solved.size(); ++m)
    for (int c = 0; c < 4; ++c) m_q[c][m_solved[m]] += eps * dq[4 * m + c];
}

void BlockSolver::refresh() {
  exchange_q_and_fringes();
  apply_bcs(m_t);
}

void BlockSolver::scaled_residual(double* out) const {
  for (std::size_t m = 0; m < m_solved.size(); ++m) {
    const std::size_t p = m_solved[m];
    out[4 * m] = m_res[0][p] / (m_p.beta * m_vol[p]);
    for (int c = 1; c < 4; ++c) out[4 * m + c] = m_res[c][p] / m_vol[p];
  }
}

void BlockSolver::precondition(const double* v, double* dq) {
  for (auto& a : m_work_rhs) a.resize(m_block.size());
  for (std::size_t m = 0; m < m_solved.size(); ++m) {
    const std::size_t p = m_solved[m];
    m_work_rhs[0][p] = v[4 * m] * m_p.beta * m_vol[p];
    for (int c = 1; c < 4; ++c) m_work_rhs[c][p] = v[4 * m + c] * m_vol[p];
  }
  sweeps(m_work_rhs, 1.0);
  for (std::size_t m = 0; m < m_solved.size(); ++m)
    for (int c = 0; c < 4; ++c) dq[4 * m + c] = m_dq[c][m_solved[m]];
}

IterationStats BlockSolver::measured_iteration(int it, ResidualScale& scale) { return judged(it, scale, iterate()); }

IterationStats BlockSolver::judged(int it, ResidualScale& scale, IterationStats s) const {
  const double norm = s.norm(m_p.beta);
  if (it == 1) scale = {norm, 0.0};
  // Relative to the largest norm so far: a block that starts quiet (an overset background whose first
  // residual is round-off) converges once its residual has fallen from its peak.
  scale.peak = std::max(scale.peak, norm);
  s.iterations = it;
  s.relative_residual = scale.peak > 0 ? norm / scale.peak : 0.0;
  // A blow-up: 1e8 times the first norm, that norm taken as at least 1e-6 (residuals of R/V are
  // O(1) in reference units while a flow develops).
  const double growth = norm / std::max(scale.first, 1e-6);
  const std::string when = fmt::format("{} {}", m_dt > 0 ? "sub-iteration" : "iteration", it);
  if (!std::isfinite(norm)) {
    check_finite(when);
    throw core::DivergedError(fmt::format("block '{}': the residual is not finite at {}: {}", m_block.name(), when,
                                          nonfinite_residual_point()));
  }
  if (growth > kBlowUp) {
    throw core::DivergedError(fmt::format(
        "block '{}': the residual grew by {:.3g} at {} (a blow-up); the largest |div u| = {:.3g} is at (i, j, k) = "
        "({}, {}, {}) (1-based)",
        m_block.name(), growth, when, s.max_divergence, s.worst[0] + 1, s.worst[1] + 1, s.worst[2] + 1));
  }
  return s;
}

void BlockSolver::begin_step(double dt, double t_new) {
  m_dt = dt;
  m_t = t_new;
  apply_bcs(t_new);  // boundary values of the new time level
}

void BlockSolver::begin_steady() { m_dt = 0.0; }

void BlockSolver::end_step() {
  std::swap(m_qnm1, m_qn);  // the oldest level is overwritten: swap instead of a copy
  m_qn = m_q;
  m_levels = std::min(m_levels + 1, 2);
}

IterationStats BlockSolver::step(double dt, double t_new) {
  begin_step(dt, t_new);
  IterationStats st;
  ResidualScale first;
  for (int it = 1; it <= m_p.max_subiterations; ++it) {
    st = measured_iteration(it, first);
    st.converged = converged(st);
    if (st.converged) break;
  }
  end_step();
  return st;
}

std::vector<double> BlockSolver::real_values(int level, int c) const {
  return grid::real_points(m_block, level == 0 ? m_q[c] : m_qnm1[c]);
}

void BlockSolver::restore(const std::array<std::vector<double>, 4>& current,
                          const std::array<std::vector<double>, 4>& previous, int levels, double t) {
  const grid::Dims n = m_block.dims();
  for (int c = 0; c < 4; ++c) {
    if (current[c].size() != static_cast<std::size_t>(n.points()) || previous[c].size() != current[c].size()) {
      throw core::InputError(fmt::format("block '{}': a stored state of {} points for a block of {}", m_block.name(),
                                         current[c].size(), n.points()));
    }
    std::size_t m = 0;
    for (int k = 0; k < n.nk; ++k)
      for (int j = 0; j < n.nj; ++j)
        for (int i = 0; i < n.ni; ++i, ++m) {
          const std::size_t p = m_block.index(i, j, k);
          m_q[c][p] = current[c][m];
          m_qnm1[c][p] = previous[c][m];
        }
  }
  m_t = t;
  m_levels = std::clamp(levels, 1, 2);
  // The receivers keep their stored values (the donors' values when they were set, as an uninterrupted
  // run holds them): re-interpolating them here would make a restart differ from a straight run.
  exchange_q();
  apply_bcs(t);
  m_qn = m_q;
}

std::array<std::vector<double>, 3> BlockSolver::vorticity() const {
  const grid::Dims n = m_block.dims();
  std::array<std::vector<double>, 3> w;
  for (auto& a : w) a.reserve(static_cast<std::size_t>(n.points()));
  for (int k = 0; k < n.nk; ++k)
    for (int j = 0; j < n.nj; ++j)
      for (int i = 0; i < n.ni; ++i) {
        const std::size_t p = m_block.index(i, j, k);
        double g[3][3] = {};  // g[a][b] = d u_a / d x_b
        for (int d = 0; d < 3; ++d) {
          const int* s = kStep[d];
          const std::size_t lo = m_block.index(i - s[0], j - s[1], k - s[2]), hi = m_block.index(i + s[0], j + s[1], k + s[2]);
          for (int a = 0; a < 3; ++a) {
            const double dxi = 0.5 * (m_q[a + 1][hi] - m_q[a + 1][lo]);
            for (int b = 0; b < 3; ++b) g[a][b] += m_S[d][b][p] * dxi;
          }
        }
        const double inv = m_vol[p] > 0 ? 1.0 / m_vol[p] : 0.0;
        w[0].push_back((g[2][1] - g[1][2]) * inv);
        w[1].push_back((g[0][2] - g[2][0]) * inv);
        w[2].push_back((g[1][0] - g[0][1]) * inv);
      }
  return w;
}

std::string BlockSolver::nonfinite_residual_point() const {
  // The first non-finite residual, else the largest |R/V| (whose square overflowed the norm).
  const grid::Dims n = m_block.dims();
  double worst = -1.0;
  std::array<int, 4> at{0, 0, 0, 0};
  for (int k = 0; k < n.nk; ++k)
    for (int j = 0; j < n.nj; ++j)
      for (int i = 0; i < n.ni; ++i) {
        const std::size_t p = m_block.index(i, j, k);
        if (!m_active[p] || m_iblank[p] != kField) continue;
        for (int c = 0; c < 4; ++c) {
          const double r = std::isfinite(m_res[c][p]) ? std::abs(m_res[c][p] / m_vol[p]) : HUGE_VAL;
          if (r > worst) worst = r, at = {i, j, k, c};
        }
      }
  const std::size_t p = m_block.index(at[0], at[1], at[2]);
  return fmt::format("the worst point (i, j, k) = ({}, {}, {}) (1-based), equation {} (|R/V| = {:.3g}), where p, u, v, w "
                     "= {:.3g}, {:.3g}, {:.3g}, {:.3g}",
                     at[0] + 1, at[1] + 1, at[2] + 1, "puvw"[at[3]], worst, m_q[0][p], m_q[1][p], m_q[2][p], m_q[3][p]);
}

void BlockSolver::check_finite(const std::string& when) const {
  const grid::Dims n = m_block.dims();
  for (int k = 0; k < n.nk; ++k)
    for (int j = 0; j < n.nj; ++j)
      for (int i = 0; i < n.ni; ++i) {
        const std::size_t p = m_block.index(i, j, k);
        if (m_iblank[p] == kHole) continue;
        for (int c = 0; c < 4; ++c) {
          if (!std::isfinite(m_q[c][p])) {
            throw core::DivergedError(fmt::format("the flow diverged at {}: block '{}', point (i, j, k) = ({}, {}, {}) "
                                                  "(1-based) has {} = {}",
                                                  when, m_block.name(), i + 1, j + 1, k + 1, "puvw"[c], m_q[c][p]));
          }
        }
      }
}

}  // namespace freeflight::flow

// The mass correction of the overset blocks enclosed by Dirichlet velocities (docs/method.md, "The
// fly's step"): its faces and area, the uniform normal velocity by either rule, its application to the
// receivers.
#include "freeflight/app/flow_system.hpp"

namespace freeflight::app {

/// A block with overset faces and no far-field or outlet face (walls, axes, periodic, slip and inlet faces fix
/// the normal velocity) holds
/// Dirichlet velocities all round: its continuity residuals sum to the net flux through its walls and
/// overset faces, which the interpolated receivers do not conserve; the block can shed that excess only
/// through the Roe pressure dissipation, slowly, and at a beta-dependent price (docs/method.md, "The
/// fly's step"). The correction takes a uniform normal velocity off the receivers on its overset faces
/// (the face plane and the two planes inside it) so that the block's continuity residuals sum to zero.
void FlowSystem::setup_mass_correction() {
  const std::size_t nb = size();
  m_mass_faces.assign(nb, {});
  m_mass_area.assign(nb, 0.0);
  m_mass_delta.assign(nb, 0.0);
  if (!m_p.mass_correction) return;
  for (std::size_t b = 0; b < nb; ++b) {
    bool open = false;
    std::vector<int> faces;
    for (int m = 0; m < 6; ++m) {
      const flow::BcType t = m_face_types[b][m];
      if (t == flow::BcType::kOverset) faces.push_back(m);
      if (t == flow::BcType::kFarfield || t == flow::BcType::kOutlet) open = true;  // where mass may leave
    }
    if (open || faces.empty() || m_whole[b] < 0) continue;  // blocks that need it are whole (make_tiles)
    const flow::BlockSolver& s = *m_local[static_cast<std::size_t>(m_whole[b])].solver;
    const grid::Block& g = *m_blocks[b];
    const grid::Dims n = g.dims();
    const int ext[3] = {n.ni, n.nj, n.nk};
    double area = 0.0;
    for (int face : faces) {
      const int d = face / 2;
      for (int k = 0; k < n.nk; ++k)
        for (int j = 0; j < n.nj; ++j)
          for (int i = 0; i < n.ni; ++i) {
            const int idx[3] = {i, j, k};
            if (idx[d] != (face % 2 ? ext[d] - 1 : 0)) continue;
            bool seam = false;  // a periodic seam's second copy counted once
            for (int e = 0; e < 3; ++e)
              seam = seam || (e != d && idx[e] == ext[e] - 1 && m_face_types[b][2 * e] == flow::BcType::kPeriodic);
            if (!seam) area += s.area_vector(d, i, j, k).norm();
          }
    }
    m_mass_faces[b] = faces;
    m_mass_area[b] = area;
  }
}

void FlowSystem::update_mass_correction() {
  if (m_p.mass_from_receiver_flux) return;  // set from the receivers at every refresh
  for (std::size_t b = 0; b < m_mass_faces.size(); ++b) {
    if (m_mass_faces[b].empty()) continue;
    const flow::BlockSolver& s = *m_local[static_cast<std::size_t>(m_whole[b])].solver;
    double net = 0.0;
    for (std::size_t p = 0; p < m_blocks[b]->size(); ++p)
      if (s.solved(p)) net += s.residual()[0][p];
    m_mass_delta[b] += net / (m_p.beta * m_mass_area[b]);
  }
}

/// The uniform normal velocity that makes the receivers' volume flux (relative to the grid) through
/// the block's inner receiver plane of its overset faces zero: a function of the interpolated
/// receivers alone, so the converged state does not depend on the iteration's path.
double FlowSystem::receiver_flux_delta(std::size_t b, const flow::BlockSolver& self) const {
  const grid::Block& g = *m_blocks[b];
  const grid::Dims n = g.dims();
  const int ext[3] = {n.ni, n.nj, n.nk};
  const auto& xt = g.velocity();
  double flux = 0.0, area = 0.0;
  for (int face : m_mass_faces[b]) {
    const int d = face / 2;
    const double sign = face % 2 ? 1.0 : -1.0;  // the outward normal
    const int plane = face % 2 ? ext[d] - 2 : 1;
    for (int k = 0; k < n.nk; ++k)
      for (int j = 0; j < n.nj; ++j)
        for (int i = 0; i < n.ni; ++i) {
          const int idx[3] = {i, j, k};
          if (idx[d] != plane) continue;
          bool seam = false;  // a periodic seam's second copy counted once
          for (int e = 0; e < 3; ++e)
            seam = seam || (e != d && idx[e] == ext[e] - 1 && m_face_types[b][2 * e] == flow::BcType::kPeriodic);
          if (seam) continue;
          const std::size_t p = g.index(i, j, k);
          const flow::Vec3 S = sign * self.area_vector(d, i, j, k);
          flow::Vec3 u = self.q(i, j, k).segment<3>(1);
          if (!xt[0].empty()) u -= flow::Vec3(xt[0][p], xt[1][p], xt[2][p]);
          flux += u.dot(S);
          area += S.norm();
        }
  }
  return area > 0 ? flux / area : 0.0;
}

void FlowSystem::apply_mass_correction(std::size_t b, flow::BlockSolver& self) {
  if (m_mass_faces.size() <= b || m_mass_faces[b].empty()) return;
  if (m_p.mass_from_receiver_flux) m_mass_delta[b] = receiver_flux_delta(b, self);
  if (m_mass_delta[b] == 0.0) return;
  const grid::Block& g = *m_blocks[b];
  const grid::Dims n = g.dims();
  const int ext[3] = {n.ni, n.nj, n.nk};
  for (int face : m_mass_faces[b]) {
    const int d = face / 2;
    const double sign = face % 2 ? 1.0 : -1.0;  // the outward normal
    for (int k = 0; k < n.nk; ++k)
      for (int j = 0; j < n.nj; ++j)
        for (int i = 0; i < n.ni; ++i) {
          const int idx[3] = {i, j, k};
          const int from_face = face % 2 ? ext[d] - 1 - idx[d] : idx[d];
          if (from_face > 2 || self.iblank()[g.index(i, j, k)] != flow::kFringe) continue;
          const flow::Vec3 nrm = sign * self.area_vector(d, i, j, k).normalized();
          flow::State q = self.q(i, j, k);
          q.segment<3>(1) -= m_mass_delta[b] * nrm;
          self.set_point(i, j, k, q);
        }
  }
}

}  // namespace freeflight::app

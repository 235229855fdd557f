// The mass correction of the overset blocks enclosed by Dirichlet velocities (docs/method.md, "The
// fly's step"): its faces and area, the uniform normal velocity by either rule, its application to the
// receivers. A corrected block may be cut into tiles: each tile sums its share, and the block's sums are
// the tiles' in tile order (one reduction), so the correction is the same at any rank count.
#include <functional>

#include "freeflight/app/flow_system.hpp"
#include "freeflight/parallel/decomposition.hpp"

namespace freeflight::app {

namespace {

/// Calls f(i, j, k) (the tile's own indices) for the tile's real points whose block index along d is
/// within [lo, hi]; `once` skips a periodic seam's second copy.
template <class F>
void for_planes(const LocalTile& lt, const std::array<int, 3>& ext, const std::array<flow::BcType, 6>& types, int d,
                int lo, int hi, bool once, F&& f) {
  const grid::Dims n = lt.grid->dims();
  for (int k = 0; k < n.nk; ++k)
    for (int j = 0; j < n.nj; ++j)
      for (int i = 0; i < n.ni; ++i) {
        const int idx[3] = {i + lt.begin[0], j + lt.begin[1], k + lt.begin[2]};
        if (idx[d] < lo || idx[d] > hi) continue;
        bool seam = false;
        for (int e = 0; e < 3 && once; ++e)
          seam = seam || (e != d && idx[e] == ext[e] - 1 && types[2 * e] == flow::BcType::kPeriodic);
        if (!seam) f(i, j, k);
      }
}

}  // namespace

/// The blocks' sums of `width` numbers that `share` adds up over one local tile (collective): the
/// tiles' shares in tile order, the same on every rank.
std::vector<std::vector<double>> FlowSystem::block_sums(
    int width, const std::function<void(std::size_t, const LocalTile&, double*)>& share) const {
  const auto w = static_cast<std::size_t>(width);
  std::vector<double> slots(w * m_tiles.size(), 0.0);
  for (const auto& lt : m_local)
    if (!m_mass_faces[lt.block].empty()) share(lt.block, lt, slots.data() + w * static_cast<std::size_t>(lt.index));
  if (m_overset) parallel::sum_all(slots.data(), static_cast<int>(slots.size()));  // one rank per slot: exact
  std::vector<std::vector<double>> out(size(), std::vector<double>(w, 0.0));
  for (std::size_t b = 0; b < size(); ++b)
    for (int t : m_tiles_of_block[b])
      for (std::size_t v = 0; v < w; ++v) out[b][v] += slots[w * static_cast<std::size_t>(t) + v];
  return out;
}

bool FlowSystem::any_mass_correction() const {
  for (const auto& f : m_mass_faces)
    if (!f.empty()) return true;
  return false;
}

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
  if (!m_p.mass_correction || !m_overset) return;
  for (std::size_t b = 0; b < nb; ++b) {
    bool open = false;
    std::vector<int> faces;
    for (int m = 0; m < 6; ++m) {
      const flow::BcType t = m_face_types[b][m];
      if (t == flow::BcType::kOverset) faces.push_back(m);
      if (t == flow::BcType::kFarfield || t == flow::BcType::kOutlet) open = true;  // where mass may leave
    }
    if (!open) m_mass_faces[b] = faces;
  }
  if (!any_mass_correction()) return;
  const auto area = block_sums(1, [this](std::size_t b, const LocalTile& lt, double* sum) {
    const auto& ext = m_global_dims[b];
    for (int face : m_mass_faces[b]) {
      const int d = face / 2, plane = face % 2 ? ext[d] - 1 : 0;
      for_planes(lt, ext, m_face_types[b], d, plane, plane, true,
                 [&](int i, int j, int k) { *sum += lt.solver->area_vector(d, i, j, k).norm(); });
    }
  });
  for (std::size_t b = 0; b < nb; ++b) m_mass_area[b] = area[b][0];
}

void FlowSystem::update_mass_correction() {
  if (m_p.mass_from_receiver_flux || !any_mass_correction()) return;  // receiver_flux: set at every refresh
  const auto net = block_sums(1, [](std::size_t, const LocalTile& lt, double* sum) {
    const flow::BlockSolver& s = *lt.solver;
    for (std::size_t p = 0; p < lt.grid->size(); ++p)
      if (s.solved(p)) *sum += s.residual()[0][p];
  });
  for (std::size_t b = 0; b < size(); ++b)
    if (!m_mass_faces[b].empty()) m_mass_delta[b] += net[b][0] / (m_p.beta * m_mass_area[b]);
}

/// The uniform normal velocity that makes the receivers' volume flux (relative to the grid) through
/// the block's inner receiver plane of its overset faces zero: a function of the interpolated
/// receivers alone, so the converged state does not depend on the iteration's path.
void FlowSystem::set_receiver_flux_deltas() {
  const auto sums = block_sums(2, [this](std::size_t b, const LocalTile& lt, double* sum) {
    const auto& ext = m_global_dims[b];
    const auto& xt = lt.grid->velocity();
    for (int face : m_mass_faces[b]) {
      const int d = face / 2;
      const double sign = face % 2 ? 1.0 : -1.0;  // the outward normal
      const int plane = face % 2 ? ext[d] - 2 : 1;
      for_planes(lt, ext, m_face_types[b], d, plane, plane, true, [&](int i, int j, int k) {
        const std::size_t p = lt.grid->index(i, j, k);
        const flow::Vec3 S = sign * lt.solver->area_vector(d, i, j, k);
        flow::Vec3 u = lt.solver->q(i, j, k).segment<3>(1);
        if (!xt[0].empty()) u -= flow::Vec3(xt[0][p], xt[1][p], xt[2][p]);
        sum[0] += u.dot(S);
        sum[1] += S.norm();
      });
    }
  });
  for (std::size_t b = 0; b < size(); ++b)
    if (!m_mass_faces[b].empty()) m_mass_delta[b] = sums[b][1] > 0 ? sums[b][0] / sums[b][1] : 0.0;
}

/// After the receivers took their interpolated values (collective when a block is corrected).
void FlowSystem::apply_mass_corrections() {
  if (!any_mass_correction()) return;
  if (m_p.mass_from_receiver_flux) set_receiver_flux_deltas();
  for (auto& lt : m_local) {
    const std::size_t b = lt.block;
    if (m_mass_faces[b].empty() || m_mass_delta[b] == 0.0) continue;
    const auto& ext = m_global_dims[b];
    flow::BlockSolver& self = *lt.solver;
    for (int face : m_mass_faces[b]) {
      const int d = face / 2;
      const double sign = face % 2 ? 1.0 : -1.0;  // the outward normal
      const int lo = face % 2 ? ext[d] - 3 : 0, hi = face % 2 ? ext[d] - 1 : 2;
      for_planes(lt, ext, m_face_types[b], d, lo, hi, false, [&](int i, int j, int k) {
        if (self.iblank()[lt.grid->index(i, j, k)] != flow::kFringe) return;
        const flow::Vec3 nrm = sign * self.area_vector(d, i, j, k).normalized();
        flow::State q = self.q(i, j, k);
        q.segment<3>(1) -= m_mass_delta[b] * nrm;
        self.set_point(i, j, k, q);
      });
    }
  }
}

}  // namespace freeflight::app

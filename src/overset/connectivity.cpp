#include "freeflight/overset/connectivity.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace freeflight::overset {
namespace {

constexpr double kTol = 1e-9;

/// Maps an index that left the real range back onto a real point across a periodic seam or an axis
/// face; false when it leaves through any other face.
bool wrap(const BlockView& v, std::array<int, 3>& p) {
  const grid::Block& b = *v.block;
  const int n[3] = {b.dims().ni, b.dims().nj, b.dims().nk};
  // The axis first: it moves i by half a turn.
  if (p[1] < 0 || p[1] >= n[1]) {
    const bool lo = p[1] < 0;
    if (v.faces[lo ? 2 : 3] != Face::kAxis || !b.periodic()[0]) return false;
    p[1] = lo ? -p[1] - 1 : 2 * n[1] - 1 - p[1];
    p[0] += (n[0] - 1) / 2;
  }
  for (int a = 0; a < 3; ++a) {
    if (p[a] >= 0 && p[a] < n[a]) continue;
    if (!b.periodic()[a]) return false;
    const int P = n[a] - 1;
    p[a] = ((p[a] % P) + P) % P;
  }
  return p[1] >= 0 && p[1] < n[1];
}

/// Calls f(i, j, k, p) for every real point of B (i fastest), p its linear index.
template <class F>
void for_each_point(const grid::Block& B, F&& f) {
  const grid::Dims n = B.dims();
  for (int k = 0; k < n.nk; ++k)
    for (int j = 0; j < n.nj; ++j)
      for (int i = 0; i < n.ni; ++i) f(i, j, k, B.index(i, j, k));
}

double solid_angle(const Vec3& a, const Vec3& b, const Vec3& c) {
  // Van Oosterom & Strackee (1983): tan(Omega/2) = a.(b x c) / (|a||b||c| + (a.b)|c| + (a.c)|b| + (b.c)|a|).
  const double la = a.norm(), lb = b.norm(), lc = c.norm();
  const double num = a.dot(b.cross(c));
  const double den = la * lb * lc + a.dot(b) * lc + a.dot(c) * lb + b.dot(c) * la;
  return 2.0 * std::atan2(num, den);
}

}  // namespace

const std::vector<std::array<int, 3>>& stencil() {
  static const std::vector<std::array<int, 3>> s = [] {
    std::vector<std::array<int, 3>> out;
    for (int d = 0; d < 3; ++d)
      for (int m : {-2, -1, 1, 2}) {
        std::array<int, 3> o{0, 0, 0};
        o[d] = m;
        out.push_back(o);
      }
    for (int d = 0; d < 3; ++d)
      for (int a : {-1, 1})
        for (int b : {-1, 1}) {
          std::array<int, 3> o{0, 0, 0};
          o[d] = a;
          o[(d + 1) % 3] = b;
          out.push_back(o);
        }
    return out;
  }();
  return s;
}

namespace {

/// The first point of the stencil round (i, j, k) (wrapped across seams and axes) whose linear index
/// satisfies `pred`, if any.
template <class P>
std::optional<std::array<int, 3>> neighbour(const BlockView& v, int i, int j, int k, P&& pred) {
  for (const auto& s : stencil()) {
    std::array<int, 3> q{i + s[0], j + s[1], k + s[2]};
    if (wrap(v, q) && pred(v.block->index(q[0], q[1], q[2]))) return q;
  }
  return std::nullopt;
}

}  // namespace

bool encloses_solid(const BlockView& v) {
  return v.faces[4] == Face::kWall && v.block->periodic()[0] && v.faces[2] == Face::kAxis &&
         v.faces[3] == Face::kAxis;
}

Solid::Solid(const grid::Block& b) {
  const int ni = b.dims().ni, nj = b.dims().nj;
  auto x = [&](int i, int j) { return b.point(i, j, 0); };
  for (int j = 0; j + 1 < nj; ++j)
    for (int i = 0; i + 1 < ni; ++i) {
      m_tri.push_back({x(i, j), x(i + 1, j), x(i + 1, j + 1)});
      m_tri.push_back({x(i, j), x(i + 1, j + 1), x(i, j + 1)});
    }
  // The ends: fans over the first and last rings of nodes (half a cell off the axis), to their
  // centres: the bottom faces of the finder's cells across the axis.
  Vec3 a0 = Vec3::Zero(), a1 = Vec3::Zero();
  for (int i = 0; i + 1 < ni; ++i) {
    a0 += x(i, 0);
    a1 += x(i, nj - 1);
  }
  a0 /= ni - 1;
  a1 /= ni - 1;
  for (int i = 0; i + 1 < ni; ++i) {
    m_tri.push_back({x(i + 1, 0), x(i, 0), a0});
    m_tri.push_back({x(i, nj - 1), x(i + 1, nj - 1), a1});
  }
  m_lo = m_hi = m_tri[0][0];
  for (const auto& t : m_tri)
    for (const auto& p : t) m_lo = m_lo.cwiseMin(p), m_hi = m_hi.cwiseMax(p);
}

double Solid::winding(const Vec3& x) const {
  double w = 0.0;
  for (const auto& t : m_tri) w += solid_angle(t[0] - x, t[1] - x, t[2] - x);
  return w / (4.0 * std::numbers::pi);
}

bool Solid::inside(const Vec3& x) const {
  if ((x.array() < m_lo.array()).any() || (x.array() > m_hi.array()).any()) return false;
  return std::abs(winding(x)) > 0.5;
}

std::array<std::array<int, 3>, 8> CellFinder::nodes(int c) const {
  std::array<std::array<int, 3>, 8> n;
  const int regular = m_cells_i * m_cells_j * m_cells_k;
  if (c < regular) {
    const int i = c % m_cells_i, j = (c / m_cells_i) % m_cells_j, k = c / (m_cells_i * m_cells_j);
    for (int m = 0; m < 8; ++m) n[m] = {i + (m & 1), j + ((m >> 1) & 1), k + ((m >> 2) & 1)};
    return n;
  }
  // Across the axis: sector i of the first ring (v = 1, u reversed) and the opposite sector i + h
  // (v = 0), a convex cell through the axis.
  c -= regular;
  const int per_face = m_half * m_cells_k;
  const bool lo = m_axis_lo && c < per_face;
  if (!lo) c -= m_axis_lo ? per_face : 0;
  const int i = c % m_half, k = c / m_half, j = lo ? 0 : m_b->dims().nj - 1;
  for (int w = 0; w < 2; ++w) {
    n[4 * w + 0] = {i + m_half, j, k + w};
    n[4 * w + 1] = {i + m_half + 1, j, k + w};
    n[4 * w + 2] = {i + 1, j, k + w};
    n[4 * w + 3] = {i, j, k + w};
  }
  return n;
}

CellFinder::CellFinder(const BlockView& v) : m_b(v.block) {
  const grid::Dims n = m_b->dims();
  m_cells_i = n.ni - 1, m_cells_j = n.nj - 1, m_cells_k = n.nk - 1;
  const bool periodic_odd = m_b->periodic()[0] && n.ni % 2 == 1;
  m_axis_lo = v.faces[2] == Face::kAxis && periodic_odd;
  m_axis_hi = v.faces[3] == Face::kAxis && periodic_odd;
  m_half = (n.ni - 1) / 2;
  const std::size_t cells =
      static_cast<std::size_t>(m_cells_i) * m_cells_j * m_cells_k +
      static_cast<std::size_t>((m_axis_lo ? 1 : 0) + (m_axis_hi ? 1 : 0)) * m_half * m_cells_k;
  m_box.resize(cells);
  m_lo = Vec3::Constant(1e300), m_hi = Vec3::Constant(-1e300);
  for (std::size_t c = 0; c < cells; ++c) {
    const auto nd = nodes(static_cast<int>(c));
    Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
    for (const auto& q : nd) {
      const Vec3 p = m_b->point(q[0], q[1], q[2]);
      lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
    }
    const Vec3 pad = 1e-9 * (hi - lo).cwiseMax(Vec3::Constant(1e-300));
    lo -= pad, hi += pad;
    m_box[c] = {lo.x(), lo.y(), lo.z(), hi.x(), hi.y(), hi.z()};
    m_lo = m_lo.cwiseMin(lo), m_hi = m_hi.cwiseMax(hi);
  }
  // About one cell per bin on average, at most 128 bins a side.
  const Vec3 ext = (m_hi - m_lo).cwiseMax(Vec3::Constant(1e-300));
  const double per = std::cbrt(static_cast<double>(cells) / (ext.x() * ext.y() * ext.z()));
  for (int a = 0; a < 3; ++a) m_nbin[a] = std::clamp(static_cast<int>(std::ceil(per * ext[a])), 1, 128);
  m_bin_size = Vec3(ext.x() / m_nbin[0], ext.y() / m_nbin[1], ext.z() / m_nbin[2]);
  const std::size_t nbins = static_cast<std::size_t>(m_nbin[0]) * m_nbin[1] * m_nbin[2];
  auto bin_range = [&](const std::array<double, 6>& b, std::array<int, 3>& lo, std::array<int, 3>& hi) {
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::clamp(static_cast<int>((b[a] - m_lo[a]) / m_bin_size[a]), 0, m_nbin[a] - 1);
      hi[a] = std::clamp(static_cast<int>((b[3 + a] - m_lo[a]) / m_bin_size[a]), 0, m_nbin[a] - 1);
    }
  };
  std::vector<int> count(nbins + 1, 0);
  for (int pass = 0; pass < 2; ++pass) {
    if (pass == 1) {
      m_start.assign(nbins + 1, 0);
      for (std::size_t q = 0; q < nbins; ++q) m_start[q + 1] = m_start[q] + count[q];
      m_items.assign(static_cast<std::size_t>(m_start[nbins]), 0);
      std::fill(count.begin(), count.end(), 0);
    }
    for (std::size_t c = 0; c < cells; ++c) {
      std::array<int, 3> lo, hi;
      bin_range(m_box[c], lo, hi);
      for (int bk = lo[2]; bk <= hi[2]; ++bk)
        for (int bj = lo[1]; bj <= hi[1]; ++bj)
          for (int bi = lo[0]; bi <= hi[0]; ++bi) {
            const std::size_t q = (static_cast<std::size_t>(bk) * m_nbin[1] + bj) * m_nbin[0] + bi;
            if (pass == 0)
              ++count[q];
            else
              m_items[static_cast<std::size_t>(m_start[q] + count[q]++)] = static_cast<int>(c);
          }
    }
  }
}

std::optional<Donor> CellFinder::find(const Vec3& x) const {
  if (!in_box(x)) return std::nullopt;
  std::array<int, 3> b;
  for (int a = 0; a < 3; ++a)
    b[a] = std::clamp(static_cast<int>((x[a] - m_lo[a]) / m_bin_size[a]), 0, m_nbin[a] - 1);
  const std::size_t q = (static_cast<std::size_t>(b[2]) * m_nbin[1] + b[1]) * m_nbin[0] + b[0];
  for (int s = m_start[q]; s < m_start[q + 1]; ++s) {
    const int c = m_items[static_cast<std::size_t>(s)];
    const auto& box = m_box[static_cast<std::size_t>(c)];
    if (x.x() < box[0] || x.y() < box[1] || x.z() < box[2] || x.x() > box[3] || x.y() > box[4] ||
        x.z() > box[5])
      continue;
    Donor d;
    d.nodes = nodes(c);
    std::array<Vec3, 8> corner;
    for (int m = 0; m < 8; ++m) corner[m] = m_b->point(d.nodes[m][0], d.nodes[m][1], d.nodes[m][2]);
    const auto u = grid::local_coordinates(corner, x);
    if (!u || (u->array() < -kTol).any() || (u->array() > 1 + kTol).any()) continue;
    d.weights = grid::CellPoint{{0, 0, 0}, u->cwiseMax(Vec3::Zero()).cwiseMin(Vec3::Ones())}.weights();
    return d;
  }
  return std::nullopt;
}

namespace {

struct Candidate {
  Donor donor;
  bool interior = false;  ///< no corner is a solid point or an outer receiver of the donor block
};

}  // namespace

Connectivity connect(const std::vector<BlockView>& blocks, const Options& o) {
  const int nb = static_cast<int>(blocks.size());
  Connectivity out;
  out.iblank.resize(nb);
  out.counts.resize(nb);
  std::vector<std::vector<char>> solid(nb), forced(nb), covered(nb), at_wall(nb), near_wall(nb);
  std::vector<std::vector<short>> owner(nb);  ///< the block whose solid holds a solid point
  std::vector<std::optional<Solid>> solids(nb);
  std::vector<CellFinder> finders;
  finders.reserve(blocks.size());
  for (int b = 0; b < nb; ++b) {
    if (encloses_solid(blocks[b])) solids[b].emplace(*blocks[b].block);
    finders.emplace_back(blocks[b]);
  }
  // Rules 1 and 2.
  for (int b = 0; b < nb; ++b) {
    const grid::Block& B = *blocks[b].block;
    const grid::Dims n = B.dims();
    solid[b].assign(B.size(), 0);
    at_wall[b].assign(B.size(), 0);
    owner[b].assign(B.size(), -1);
    forced[b].assign(B.size(), 0);
    near_wall[b].assign(B.size(), 0);
    covered[b].assign(B.size(), 0);
    out.iblank[b].assign(B.size(), kField);
    const int ext[3] = {n.ni, n.nj, n.nk};
    for (int k = 0; k < n.nk; ++k)
      for (int j = 0; j < n.nj; ++j)
        for (int i = 0; i < n.ni; ++i) {
          const std::size_t p = B.index(i, j, k);
          const int idx[3] = {i, j, k};
          for (int f = 0; f < 6; ++f) {
            const int d = f / 2, dist = f % 2 == 0 ? idx[d] : ext[d] - 1 - idx[d];
            if (blocks[b].faces[f] == Face::kOverset && dist < o.layers) forced[b][p] = 1;
            if (blocks[b].faces[f] == Face::kWall && dist < o.wall_layers) near_wall[b][p] = 1;
          }
          const Vec3 x = B.point(i, j, k);
          for (int D = 0; D < nb; ++D)
            if (D != b && solids[D] && solids[D]->inside(x))
              solid[b][p] = 1, owner[b][p] = static_cast<short>(D);
        }
  }
  // Candidate donors of every point (rule 3's cells and rule 5's choice).
  std::vector<std::vector<std::vector<Candidate>>> cand(nb);
  auto corner_flags = [&](const Donor& d, const std::vector<char>& flags) {
    const grid::Block& B = *blocks[d.block].block;
    for (const auto& q : d.nodes)
      if (flags[B.index(q[0], q[1], q[2])]) return true;
    return false;
  };
  for (int b = 0; b < nb; ++b) {
    const grid::Block& B = *blocks[b].block;
    const grid::Dims n = B.dims();
    cand[b].resize(B.size());
    for (int k = 0; k < n.nk; ++k)
      for (int j = 0; j < n.nj; ++j)
        for (int i = 0; i < n.ni; ++i) {
          const std::size_t p = B.index(i, j, k);
          if (solid[b][p]) continue;
          const Vec3 x = B.point(i, j, k);
          for (int D = 0; D < nb; ++D) {
            if (D == b || !finders[D].in_box(x)) continue;
            const auto found = finders[D].find(x);
            if (!found) continue;
            Candidate c;
            c.donor = *found;
            c.donor.block = D;
            const grid::Block& DB = *blocks[D].block;
            double vol = 0.0;
            for (const auto& q : c.donor.nodes) vol += DB.volume(q[0], q[1], q[2]);
            c.donor.volume = vol / 8.0;
            c.interior = !corner_flags(c.donor, solid[D]) && !corner_flags(c.donor, forced[D]);
            const bool finer = c.donor.volume < B.volume(i, j, k) || corner_flags(c.donor, near_wall[D]);
            if (c.interior && finer && !forced[b][p] && !near_wall[b][p]) covered[b][p] = 1;
            cand[b][p].push_back(c);
          }
        }
  }
  // Rule 4.
  for (int b = 0; b < nb; ++b) {
    const grid::Block& B = *blocks[b].block;
    auto& ib = out.iblank[b];
    for_each_point(B, [&](int i, int j, int k, std::size_t p) {
      if (solid[b][p]) {
        ib[p] = kHole;
      } else if (forced[b][p]) {
        ib[p] = kFringe;
      } else if (covered[b][p]) {
        const bool reached = neighbour(blocks[b], i, j, k, [&](std::size_t q) {
                               return !solid[b][q] && !forced[b][q] && !covered[b][q];
                             }).has_value();
        ib[p] = reached ? kFringe : kHole;
      }
    });
  }
  // Rule 6: a solid point a solved stencil reaches (where a component's solid cuts another component
  // grid's solved region, e.g. a wing root in the body) takes the state of the nearest wall node of the
  // solid: the no-slip velocity and the wall pressure.
  for (int b = 0; b < nb; ++b) {
    const grid::Block& B = *blocks[b].block;
    auto& ib = out.iblank[b];
    for_each_point(B, [&](int i, int j, int k, std::size_t p) {
      if (solid[b][p] && neighbour(blocks[b], i, j, k, [&](std::size_t q) { return ib[q] == kField; }))
        at_wall[b][p] = 1;
    });
    for (std::size_t p = 0; p < B.size(); ++p)
      if (at_wall[b][p]) ib[p] = kFringe;
  }
  auto nearest_wall_node = [&](int D, const Vec3& x) {
    const grid::Block& DB = *blocks[D].block;
    const grid::Dims n = DB.dims();
    Donor d;
    d.block = D;
    double best = 1e300;
    for (int j = 0; j < n.nj; ++j)
      for (int i = 0; i + 1 < n.ni; ++i) {
        const double r = (DB.point(i, j, 0) - x).squaredNorm();
        if (r < best) best = r, d.nodes.fill({i, j, 0});
      }
    d.weights.fill(0.0);
    d.weights[0] = 1.0;
    return d;
  };
  // Rule 5: among the cells without a hole corner, those with only field corners, then the finest.
  // With no such cell, the cell with the most weight on its other corners, the hole corners' weights
  // given to those (a partial donor, lower order: counted).
  Candidate partial;  // the last partial donor made (used at once by the caller)
  auto choose = [&](int b, std::size_t p) -> const Candidate* {
    const Candidate* best = nullptr;
    int best_rank = 3;
    double best_share = 0.0;
    for (const auto& c : cand[b][p]) {
      const grid::Block& DB = *blocks[c.donor.block].block;
      const auto& dib = out.iblank[c.donor.block];
      bool hole = false, all_field = true;
      double share = 0.0;
      for (int m = 0; m < 8; ++m) {
        const auto& q = c.donor.nodes[m];
        const auto v = dib[DB.index(q[0], q[1], q[2])];
        hole = hole || v == kHole;
        all_field = all_field && v == kField;
        if (v != kHole) share += c.donor.weights[m];
      }
      const int rank = hole ? 2 : (all_field ? 0 : 1);
      const bool better = rank < best_rank || (rank == best_rank && (rank == 2 ? share > best_share
                                                                               : c.donor.volume < best->donor.volume));
      if (rank == 2 && share < 0.25) continue;  // mostly holes: not a donor
      if (!best || better) {
        best = &c;
        best_rank = rank;
        best_share = share;
      }
    }
    if (best && best_rank == 2) {
      Candidate c = *best;
      const grid::Block& DB = *blocks[c.donor.block].block;
      for (int m = 0; m < 8; ++m) {
        const auto& q = c.donor.nodes[m];
        c.donor.weights[m] = out.iblank[c.donor.block][DB.index(q[0], q[1], q[2])] == kHole ? 0.0 : c.donor.weights[m] / best_share;
      }
      partial = c;
      return &partial;
    }
    return best;
  };
  // Rule 5 for every receiver, and the checks.
  out.first.assign(static_cast<std::size_t>(nb) + 1, 0);
  for (int b = 0; b < nb; ++b) {
    const grid::Block& B = *blocks[b].block;
    const grid::Dims n = B.dims();
    auto& ib = out.iblank[b];
    for (int k = 0; k < n.nk; ++k)
      for (int j = 0; j < n.nj; ++j)
        for (int i = 0; i < n.ni; ++i) {
          const std::size_t p = B.index(i, j, k);
          const bool revived = o.previous && o.previous->iblank[b][p] == kHole && ib[p] != kHole;
          if (revived) {
            // From the finest cell without a hole corner; a point that left a solid without one, from
            // the solid's nearest wall node.
            if (const Candidate* c = choose(b, p)) {
              out.revived.push_back({b, {i, j, k}, c->donor});
            } else if (const int D = o.previous->solid_owner[b][p]; D >= 0) {
              out.revived.push_back({b, {i, j, k}, nearest_wall_node(D, B.point(i, j, k))});
            } else {
              ++out.stale;
            }
          }
          if (ib[p] == kField) {
            ++out.counts[b].field;
            if (const auto q = neighbour(blocks[b], i, j, k, [&](std::size_t r) { return ib[r] == kHole; })) {
              out.problems.push_back(
                  {b,
                   {i, j, k},
                   fmt::format("the stencil of this solved point reaches the hole point ({}, {}, {})",
                               (*q)[0] + 1, (*q)[1] + 1, (*q)[2] + 1)});
            }
            continue;
          }
          if (ib[p] == kHole) {
            ++out.counts[b].hole;
            continue;
          }
          ++out.counts[b].fringe;
          if (at_wall[b][p]) {
            ++out.counts[b].wall;
            out.receivers.push_back({b, {i, j, k}, nearest_wall_node(owner[b][p], B.point(i, j, k))});
            continue;
          }
          const Candidate* best = choose(b, p);
          if (!best) {
            out.problems.push_back(
                {b,
                 {i, j, k},
                 cand[b][p].empty()
                     ? "this receiver lies in no cell of another block"
                     : "every cell of another block that holds this receiver has a hole corner"});
            continue;
          }
          if (best == &partial) ++out.counts[b].partial;
          out.receivers.push_back({b, {i, j, k}, best->donor});
        }
    out.first[static_cast<std::size_t>(b) + 1] = out.receivers.size();
  }
  out.solid_owner = std::move(owner);
  return out;
}

std::vector<std::string> summary(const std::vector<BlockView>& blocks, const Connectivity& c) {
  std::vector<std::string> out;
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    out.push_back(fmt::format(
        "{}: {} field, {} fringe ({} of them inside a solid, from its wall; {} from partial donors), {} hole points",
        blocks[b].block->name(), c.counts[b].field, c.counts[b].fringe, c.counts[b].wall, c.counts[b].partial,
        c.counts[b].hole));
  }
  return out;
}

}  // namespace freeflight::overset

// The overset system's sub-iterations accelerated by Anderson mixing (flow.anderson_depth; docs/method.md,
// "Anderson acceleration"): one sub-iteration (every tile's sweeps, the enclosed blocks' mass correction)
// is the map G of the tiles' solved states and the mass corrections' uniform velocities; after it the
// mixer combines the last iterates, and the exchange then sets the receivers from the mixed states.
#include <cmath>

#include "freeflight/app/flow_system.hpp"
#include "freeflight/core/logger.hpp"
#include "freeflight/parallel/decomposition.hpp"

namespace freeflight::app {

namespace {
/// The weight of a mass correction's uniform velocity against one point's state in the mixed vector: it
/// moves the receivers of a whole overset face. Measured on the fly (steps 76-78 from the tethered snapshot
/// at 75, depth 10, far tiles every 2nd, 30 sub-iterations): median max |div u| 3.5e-3 with the corrections
/// left out of the mix, 1.0e-3 with them at weight 30 (300: 1.2e-3).
constexpr double kMassWeight = 30.0;
}  // namespace

/// At a step's start (unsteady overset steps, flow.anderson_depth > 0): the points mixed (every solved
/// point of the tiles that take every sub-iteration; far tiles are left out, they change in jumps) and an
/// empty history.
void FlowSystem::begin_anderson() {
  m_anderson_points.clear();
  m_anderson_on = m_p.anderson_depth > 0 && m_overset;
  if (!m_anderson_on) return;
  std::vector<flow::AndersonMixer::Segment> segments;
  std::size_t n = 0;
  for (std::size_t l = 0; l < m_local.size(); ++l) {
    const int t = m_local[l].index;
    if (m_p.far_tiles_every > 1 && !m_far.empty() && m_far[static_cast<std::size_t>(t)] >= 0) continue;
    std::vector<std::size_t> points;
    const flow::BlockSolver& s = *m_local[l].solver;
    for (std::size_t p = 0; p < m_local[l].grid->size(); ++p)
      if (s.solved(p)) points.push_back(p);
    segments.push_back({t, n, n + 4 * points.size()});
    n += 4 * points.size();
    m_anderson_points.emplace_back(l, std::move(points));
  }
  const std::size_t replicated = n;
  n += m_mass_delta.size();  // the same on every rank
  // Kept from step to step (its columns' storage; the history starts anew).
  if (m_anderson)
    m_anderson->restart(n, std::move(segments), static_cast<int>(m_tiles.size()), replicated);
  else
    m_anderson = std::make_unique<flow::AndersonMixer>(m_p.anderson_depth, n, std::move(segments),
                                                       static_cast<int>(m_tiles.size()), replicated);
  m_anderson_x.assign(n, 0.0), m_anderson_g.assign(n, 0.0);
}

/// The mixed unknowns: p / sqrt(beta), u, v, w at the points (so that a pressure wave and the velocity it
/// carries weigh alike), then the mass corrections.
void FlowSystem::anderson_pack(std::vector<double>& v) const {
  const double wp = 1.0 / std::sqrt(m_p.beta);
  std::size_t n = 0;
  for (const auto& [l, points] : m_anderson_points) {
    const auto q = m_local[l].solver->state_arrays();
    const double *p = q[0]->data(), *u = q[1]->data(), *w = q[2]->data(), *z = q[3]->data();
    for (std::size_t i : points) v[n] = wp * p[i], v[n + 1] = u[i], v[n + 2] = w[i], v[n + 3] = z[i], n += 4;
  }
  for (double d : m_mass_delta) v[n++] = kMassWeight * d;
}

void FlowSystem::anderson_unpack(const std::vector<double>& v) {
  const double sp = std::sqrt(m_p.beta);
  std::size_t n = 0;
  for (const auto& [l, points] : m_anderson_points) {
    const auto q = m_local[l].solver->state_arrays();
    double *p = q[0]->data(), *u = q[1]->data(), *w = q[2]->data(), *z = q[3]->data();
    for (std::size_t i : points) p[i] = sp * v[n], u[i] = v[n + 1], w[i] = v[n + 2], z[i] = v[n + 3], n += 4;
  }
  for (double& d : m_mass_delta) d = v[n++] / kMassWeight;
}

/// After the sweeps and the mass correction's update: the mixed iterate in place of G(x).
void FlowSystem::anderson_mix() {
  anderson_pack(m_anderson_g);
  const int restarts = m_anderson->restarts();
  m_anderson->mix(m_anderson_x, m_anderson_g, [this](std::vector<double>& slots, int width) {
    parallel::sum_all(slots.data(), static_cast<int>(slots.size()));  // one rank per slot: exact
    std::vector<double> total(static_cast<std::size_t>(width), 0.0);
    for (std::size_t t = 0; t < m_tiles.size(); ++t)
      for (int v = 0; v < width; ++v) total[static_cast<std::size_t>(v)] += slots[t * static_cast<std::size_t>(width) + static_cast<std::size_t>(v)];
    return total;
  });
  if (m_anderson->restarts() > restarts)
    core::logger().debug("flow.anderson_depth: the residual of the mixed sub-iterations grew {}-fold; the history "
                         "was dropped", flow::AndersonMixer::kRestartGrowth);
  anderson_unpack(m_anderson_g);
}

}  // namespace freeflight::app

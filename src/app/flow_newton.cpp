// FlowSystem::step by Newton-Krylov sub-iterations (docs/method.md, "The fly's step"): every Newton step
// solves J dq = -F for the solved points of every block at once by GMRES, J dq by a difference of
// residuals (each block's fringes, halos and boundary conditions refreshed from the perturbed state, so
// the overset coupling is inside J), the LU-SGS sweeps of each block as preconditioner.
#include <cmath>
#include <algorithm>
#include <functional>

#include "freeflight/app/flow_system.hpp"
#include "freeflight/core/logger.hpp"
#include "freeflight/flow/krylov.hpp"
#include "freeflight/parallel/decomposition.hpp"

namespace freeflight::app {
namespace {

/// The solved unknowns of every block as one vector (block after block) and the residual F at a state.
class NewtonSystem {
 public:
  NewtonSystem(std::vector<flow::BlockSolver*> s, std::function<void()> refresh)
      : m_s(std::move(s)), m_refresh(std::move(refresh)) {}

  /// The current state as the base; the blocks' offsets in the vector.
  void keep_base() {
    m_offset.assign(1, 0);
    for (auto& s : m_s) {
      s->keep_base();
      m_offset.push_back(m_offset.back() + s->unknowns());
    }
  }
  std::size_t size() const { return m_offset.back(); }

  /// The state base + eps dq (nullptr: the base), refreshed, and its scaled residual into f.
  void residual(const double* dq, double eps, std::vector<double>& f, std::vector<flow::IterationStats>& each,
                std::vector<flow::ResidualScale>& scale, int it) {
    set(dq, eps);
    f.resize(size());
    each.clear();
    for (std::size_t b = 0; b < m_s.size(); ++b) {
      each.push_back(m_s[b]->evaluate(it, scale[b]));
      m_s[b]->scaled_residual(f.data() + m_offset[b]);
    }
  }
  /// The state base + eps dq, refreshed (receivers from their donors, halos, boundary conditions).
  void set(const double* dq, double eps) {
    for (std::size_t b = 0; b < m_s.size(); ++b) m_s[b]->set_from_base(dq ? dq + m_offset[b] : nullptr, eps);
    m_refresh();
  }
  void precondition(const std::vector<double>& v, std::vector<double>& z) {
    z.resize(size());
    for (std::size_t b = 0; b < m_s.size(); ++b) m_s[b]->precondition(v.data() + m_offset[b], z.data() + m_offset[b]);
  }

 private:
  std::vector<flow::BlockSolver*> m_s;
  std::function<void()> m_refresh;
  std::vector<std::size_t> m_offset;
};

double dot_all(const std::vector<double>& a, const std::vector<double>& b) {
  double s = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) s += a[i] * b[i];
  parallel::sum_all(&s, 1);
  return s;
}

}  // namespace

flow::IterationStats FlowSystem::step_newton_krylov(double dt, double t, const Watch& watch) {
  const std::vector<flow::BlockSolver*> solvers = local_solvers();
  for (auto* s : solvers) s->begin_step(dt, t);
  // Not combined with the mass correction yet: updated between Newton steps it drove the fly's step
  // away (docs/method.md, "The fly's step"), so the receivers stay the interpolated values here.
  m_mass_faces.assign(size(), {});
  m_mass_delta.assign(size(), 0.0);
  NewtonSystem sys(solvers, [this] { refresh_all(); });
  std::vector<flow::ResidualScale> scale(solvers.size()), probe_scale(solvers.size());
  std::vector<flow::IterationStats> each, probe_each, blocks;
  std::vector<double> f0, f, b, dq;
  double peak = 0.0, points = 0.0;
  int evaluations = 0;
  flow::IterationStats all;
  flow::KrylovOperators ops;
  ops.dot = dot_all;
  ops.precondition = [&](const std::vector<double>& v, std::vector<double>& z) { sys.precondition(v, z); };
  ops.apply = [&](const std::vector<double>& z, std::vector<double>& out) {
    // J z by a forward difference: a perturbation of RMS 1e-7 (in u_ref units) at the solved points.
    const double zn = std::sqrt(dot_all(z, z) / std::max(points, 1.0));
    const double eps = zn > 0 ? 1e-7 / zn : 1.0;
    sys.residual(z.data(), eps, f, probe_each, probe_scale, 1);
    ++evaluations;
    out.resize(f.size());
    for (std::size_t i = 0; i < f.size(); ++i) out[i] = (f[i] - f0[i]) / eps;
  };
  while (true) {
    sys.keep_base();
    sys.residual(nullptr, 0.0, f0, each, scale, ++evaluations);
    all = m_overset ? gather_stats(each, evaluations, peak, &blocks) : system_stats(each, evaluations, m_p.beta, peak);
    if (!m_overset) blocks = each;
    points = 4.0 * all.points;
    all.converged = all.relative_residual < m_p.residual_drop && all.max_divergence < m_p.divergence_tolerance;
    if (watch) watch(evaluations, blocks, all);
    const int budget = m_p.max_subiterations - evaluations - 1;  // one evaluation kept for the end
    if (all.converged || budget <= 0) break;
    for (auto* s : solvers) s->prepare_preconditioner();
    b.resize(f0.size());
    for (std::size_t i = 0; i < f0.size(); ++i) b[i] = -f0[i];
    const flow::KrylovResult k =
        flow::gmres(ops, b, dq, {m_p.krylov_vectors, std::min(m_p.krylov_vectors, budget), m_p.krylov_tolerance});
    core::logger().debug("newton step at evaluation {}: GMRES {} iterations, linear residual {:.3e} of its start",
                         evaluations, k.iterations, k.initial_norm > 0 ? k.final_norm / k.initial_norm : 0.0);
    sys.set(dq.data(), 1.0);
  }
  for (auto* s : solvers) s->end_step();
  all.iterations = evaluations;
  return all;
}

}  // namespace freeflight::app

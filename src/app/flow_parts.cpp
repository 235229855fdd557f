#include "freeflight/app/flow_parts.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>

#include "freeflight/core/error.hpp"
#include "freeflight/core/logger.hpp"
#include "freeflight/grid/block.hpp"

namespace freeflight::app {

flow::FaceBc face_bc(const config::BoundaryConfig& b, const std::string& where) {
  flow::FaceBc f;
  const std::string& t = b.type;
  if (t == "wall")
    f.type = flow::BcType::kWall;
  else if (t == "farfield")
    f.type = flow::BcType::kFarfield;
  else if (t == "inlet")
    f.type = flow::BcType::kInlet;
  else if (t == "outlet")
    f.type = flow::BcType::kOutlet;
  else if (t == "slip" || t == "symmetry")
    f.type = flow::BcType::kSlip;
  else if (t == "periodic")
    f.type = flow::BcType::kPeriodic;
  else if (t == "overset")
    f.type = flow::BcType::kOverset;
  else if (t == "axis")
    f.type = flow::BcType::kAxis;
  else
    throw core::InputError(
        fmt::format("{}: boundary type '{}' is not implemented yet in the flow solver", where, t));
  f.velocity = flow::Vec3(b.velocity[0], b.velocity[1], b.velocity[2]);
  f.pressure = b.pressure;
  f.angular_frequency = b.angular_frequency;
  return f;
}

overset::Face face_role(const std::string& type) {
  if (type == "wall") return overset::Face::kWall;
  if (type == "overset") return overset::Face::kOverset;
  if (type == "axis") return overset::Face::kAxis;
  return overset::Face::kOther;
}

std::array<overset::Face, 6> face_roles(const config::CaseConfig& c, std::size_t b) {
  const auto& bs = c.grid->blocks[b].boundaries;
  const config::BoundaryConfig* f[6] = {&bs.imin, &bs.imax, &bs.jmin, &bs.jmax, &bs.kmin, &bs.kmax};
  std::array<overset::Face, 6> r{};
  for (int m = 0; m < 6; ++m) r[static_cast<std::size_t>(m)] = face_role(f[m]->type);
  return r;
}

flow::FlowParams flow_params(const config::FlowConfig& fc, double reynolds) {
  flow::FlowParams p;
  p.beta = fc.beta;
  p.cfl = fc.cfl_tau;
  p.nu = 1.0 / reynolds;
  p.kappa = fc.muscl_kappa;
  p.limiter = fc.limiter;
  p.max_subiterations = static_cast<int>(fc.max_subiterations);
  p.residual_drop = fc.residual_drop;
  p.divergence_tolerance = fc.divergence_tolerance;
  p.wall_pressure = fc.wall_pressure == "acceleration"    ? flow::WallPressure::kAcceleration
                    : fc.wall_pressure == "zero_gradient" ? flow::WallPressure::kZeroGradient
                                                          : flow::WallPressure::kExtrapolate;
  return p;
}

OversetCoupling::OversetCoupling(const config::CaseConfig& c, std::size_t blocks) {
  for (std::size_t n = 0; n < blocks; ++n) {
    const auto& bs = c.grid->blocks[n].boundaries;
    const config::BoundaryConfig* f[6] = {&bs.imin, &bs.imax, &bs.jmin, &bs.jmax, &bs.kmin, &bs.kmax};
    overset::BlockView v;
    for (int m = 0; m < 6; ++m) v.faces[static_cast<std::size_t>(m)] = face_role(f[m]->type);
    m_views.push_back(v);
  }
}

void OversetCoupling::rebuild(const std::string& when) {
  const bool first = m_conn.iblank.empty();
  for (std::size_t n = 0; n < m_views.size(); ++n) m_views[n].block = &(*m_solvers)[n]->block();
  overset::Options o;
  if (!first) o.previous = &m_conn;
  m_conn = overset::connect(m_views, o);
  ++m_generation;
  if (!m_conn.problems.empty()) {
    std::string list;
    for (std::size_t m = 0; m < std::min<std::size_t>(m_conn.problems.size(), 5); ++m) {
      const auto& pr = m_conn.problems[m];
      list += fmt::format("\n  block '{}' point ({}, {}, {}) (1-based): {}",
                          m_views[static_cast<std::size_t>(pr.block)].block->name(), pr.point[0] + 1,
                          pr.point[1] + 1, pr.point[2] + 1, pr.what);
    }
    throw core::InputError(
        fmt::format("the overset grids cannot be connected {} ({} points):{}\nthe blocks must overlap by a "
                    "few cells of the coarser "
                    "block, and a component's outer faces must lie inside another block (docs/overset.md)",
                    when, m_conn.problems.size(), list));
  }
  for (std::size_t n = 0; n < m_views.size(); ++n) (*m_solvers)[n]->iblank() = m_conn.iblank[n];
  for (const auto& r : m_conn.revived) {
    const flow::BlockSolver& d = *(*m_solvers)[static_cast<std::size_t>(r.donor.block)];
    (*m_solvers)[static_cast<std::size_t>(r.block)]->set_point_all_levels(
        r.point[0], r.point[1], r.point[2],
        overset::interpolate(r.donor, [&](int i, int j, int k) { return d.q(i, j, k); }));
  }
  if (first) {
    for (const auto& line : overset::summary(m_views, m_conn)) core::logger().info("overset: {}", line);
  }
  long long partial = 0;
  for (const auto& n : m_conn.counts) partial += n.partial;
  if (partial > 0) core::logger().debug("overset {}: {} receivers from partial donors", when, partial);
  if (m_conn.stale > 0) {
    core::logger().warn("overset {}: {} points came out of holes with no donor and keep their old values", when,
                        m_conn.stale);
  }
}

void OversetCoupling::fill(std::size_t b, flow::BlockSolver& self) const {
  if (m_conn.first.empty()) return;
  for (std::size_t r = m_conn.first[b]; r < m_conn.first[b + 1]; ++r) {
    const auto& rec = m_conn.receivers[r];
    const flow::BlockSolver& d = *(*m_solvers)[static_cast<std::size_t>(rec.donor.block)];
    self.set_point(rec.point[0], rec.point[1], rec.point[2],
                   overset::interpolate(rec.donor, [&](int i, int j, int k) { return d.q(i, j, k); }));
  }
}

Locator OversetCoupling::locator() const {
  // The cell finders of the blocks where they are, remade after each rebuild (the blocks moved).
  struct Cache {
    long generation = -1;
    std::vector<overset::CellFinder> finders;
  };
  auto cache = std::make_shared<Cache>();
  return [this, cache](const flow::Vec3& x) -> std::optional<std::pair<int, overset::Donor>> {
    if (cache->generation != m_generation) {
      cache->finders.clear();
      for (const auto& v : m_views) cache->finders.emplace_back(v);
      cache->generation = m_generation;
    }
    std::optional<std::pair<int, overset::Donor>> best;
    for (std::size_t n = 0; n < m_views.size(); ++n) {
      auto d = cache->finders[n].find(x);
      if (!d) continue;
      const grid::Block& b = *m_views[n].block;
      bool hole = false;
      double vol = 0.0;
      for (const auto& q : d->nodes) {
        hole = hole || m_conn.iblank[n][b.index(q[0], q[1], q[2])] == overset::kHole;
        vol += b.volume(q[0], q[1], q[2]);
      }
      d->volume = vol / 8.0;
      if (!hole && (!best || d->volume < best->second.volume)) best = std::make_pair(static_cast<int>(n), *d);
    }
    return best;
  };
}

void make_overset_solvers(const config::CaseConfig& c, const std::vector<grid::Block>& blocks,
                          const flow::FlowParams& p, OversetCoupling& ov, Solvers& solvers) {
  const char* names[6] = {"imin", "imax", "jmin", "jmax", "kmin", "kmax"};
  solvers.clear();
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    const auto& bs = c.grid->blocks[b].boundaries;
    const config::BoundaryConfig* faces[6] = {&bs.imin, &bs.imax, &bs.jmin, &bs.jmax, &bs.kmin, &bs.kmax};
    std::array<flow::FaceBc, 6> fbc;
    for (int f = 0; f < 6; ++f)
      fbc[f] = face_bc(*faces[f], fmt::format("grid.blocks[{}].boundaries.{}", b, names[f]));
    flow::Coupling coupling;
    coupling.fringe = [o = &ov, b](flow::BlockSolver& self) { o->fill(b, self); };
    solvers.push_back(std::make_unique<flow::BlockSolver>(blocks[b], fbc, p, coupling));
  }
  ov.attach(&solvers);
}

flow::IterationStats step_blocks(Solvers& solvers, double dt, double t, int max_subiterations) {
  if (solvers.size() == 1) return solvers[0]->step(dt, t);
  for (auto& s : solvers) s->begin_step(dt, t);
  std::vector<flow::ResidualScale> scale(solvers.size());
  flow::IterationStats all;
  for (int it = 1; it <= max_subiterations; ++it) {
    all = flow::IterationStats{};
    bool converged = true;
    for (std::size_t b = 0; b < solvers.size(); ++b) {
      const flow::IterationStats st = solvers[b]->subiteration(it, scale[b]);
      converged = converged && solvers[b]->converged(st);
      for (int v = 0; v < 4; ++v) all.residual[v] = std::max(all.residual[v], st.residual[v]);
      all.relative_residual = std::max(all.relative_residual, st.relative_residual);
      if (b == 0 || st.max_divergence > all.max_divergence)
        all.max_divergence = st.max_divergence, all.worst = st.worst;
    }
    all.iterations = it;
    all.converged = converged;
    if (converged) break;
  }
  for (auto& s : solvers) s->end_step();
  return all;
}

std::vector<io::XdmfBlock> write_blocks(io::SnapshotWriter& w, const Solvers& solvers,
                                        const std::vector<io::Hyperslab>& parts) {
  std::vector<io::XdmfBlock> xdmf;
  for (std::size_t n = 0; n < solvers.size(); ++n) {
    const flow::BlockSolver& s = *solvers[n];
    const io::Hyperslab& part = parts[n];
    const grid::Block& b = s.block();
    const std::string g = "blocks/" + b.name();
    w.field(g, "x", part, grid::real_points(b, b.x()), "L_ref");
    w.field(g, "y", part, grid::real_points(b, b.y()), "L_ref");
    w.field(g, "z", part, grid::real_points(b, b.z()), "L_ref");
    for (int c = 0; c < 4; ++c) {
      w.field(g, kVar[c], part, s.real_values(0, c), kVarUnits[c]);
      w.field(g, std::string(kVar[c]) + "_previous", part, s.real_values(1, c), kVarUnits[c]);
    }
    std::vector<std::int8_t> ib;
    ib.reserve(part.size());
    for (int k = 0; k < b.dims().nk; ++k)
      for (int j = 0; j < b.dims().nj; ++j)
        for (int i = 0; i < b.dims().ni; ++i) ib.push_back(s.iblank()[b.index(i, j, k)]);
    w.field(g, "iblank", part, ib, "1 field point, 0 hole, -1 fringe receiver");
    const auto vort = s.vorticity();
    for (int c = 0; c < 3; ++c)
      w.field(g, fmt::format("vorticity_{}", "xyz"[c]), part, vort[c], "u_ref / L_ref");
    io::XdmfBlock xb;
    xb.name = b.name();
    xb.dims = part.global;
    xb.scalars = {"p", "iblank"};
    xb.vectors = {{"velocity", {"u", "v", "w"}},
                  {"vorticity", {"vorticity_x", "vorticity_y", "vorticity_z"}}};
    xdmf.push_back(xb);
  }
  return xdmf;
}

void read_blocks(const io::SnapshotReader& r, Solvers& solvers, const std::vector<io::Hyperslab>& parts) {
  for (std::size_t b = 0; b < solvers.size(); ++b) {
    const std::string g = "blocks/" + solvers[b]->block().name();
    std::array<std::vector<double>, 4> current, previous;
    for (int v = 0; v < 4; ++v) {
      current[v] = r.field(g, kVar[v], parts[b]);
      previous[v] = r.field(g, std::string(kVar[v]) + "_previous", parts[b]);
    }
    solvers[b]->restore(current, previous, r.info().time_levels, r.info().time);
  }
}

std::unique_ptr<io::CsvWriter> open_series(const std::string& out_dir, const std::string& name,
                                           const std::vector<std::string>& columns, const std::string& units,
                                           std::int64_t resume_after, const std::string& earlier_dir) {
  const std::string path = (std::filesystem::path(out_dir) / name).string();
  if (resume_after < 0) return std::make_unique<io::CsvWriter>(path, columns, units);
  const std::string earlier =
      earlier_dir.empty() ? std::string() : (std::filesystem::path(earlier_dir) / name).string();
  return std::make_unique<io::CsvWriter>(path, columns, units, resume_after, earlier);
}

std::vector<std::size_t> solid_blocks(const config::CaseConfig& c, const std::vector<grid::Block>& blocks) {
  std::vector<std::size_t> out;
  for (std::size_t b = 0; b < blocks.size(); ++b)
    if (overset::encloses_solid({&blocks[b], face_roles(c, b)})) out.push_back(b);
  return out;
}

}  // namespace freeflight::app

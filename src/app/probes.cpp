#include "freeflight/app/probes.hpp"

#include <fmt/format.h>

#include <filesystem>

#include "freeflight/core/error.hpp"
#include "freeflight/core/files.hpp"
#include "freeflight/core/logger.hpp"
#include "freeflight/parallel/environment.hpp"

namespace freeflight::app {
namespace {

constexpr const char* kSampleUnits =
    "non-dimensional (reference length, velocity, density): s = distance along the line (0 for a point probe), "
    "x y z position, p pressure, u v w velocity";

}  // namespace

Sampler::Sampler(const Locator& locate, std::vector<flow::Vec3> points, std::string what, bool relocate)
    : m_points(std::move(points)), m_cells(m_points.size()), m_owner(m_points.size()), m_what(std::move(what)) {
  if (relocate) m_locate = locate;
  place(locate);
}

std::vector<flow::State> Sampler::sample(const FlowSystem& f) {
  if (m_locate) place(m_locate);
  std::vector<double> values(4 * m_points.size(), 0.0);
  for (std::size_t m = 0; m < m_points.size(); ++m) {
    if (-m_owner[m] != parallel::world_rank() || !m_cells[m]) continue;
    const auto& [b, donor] = *m_cells[m];
    const flow::BlockSolver& bs = f.tile_solver(static_cast<std::size_t>(b));
    const flow::State q = overset::interpolate(donor, [&](int i, int j, int k) { return bs.q(i, j, k); });
    for (int v = 0; v < 4; ++v) values[4 * m + v] = q[v];
  }
  parallel::sum_all(values.data(), static_cast<int>(values.size()));
  std::vector<flow::State> out(m_points.size());
  for (std::size_t m = 0; m < m_points.size(); ++m) {
    out[m] = flow::State(values[4 * m], values[4 * m + 1], values[4 * m + 2], values[4 * m + 3]);
  }
  return out;
}

void Sampler::place(const Locator& locate) {
  for (std::size_t m = 0; m < m_points.size(); ++m) {
    m_cells[m] = locate(m_points[m]);
    m_owner[m] = m_cells[m] ? -static_cast<double>(parallel::world_rank()) : -1e9;
  }
  parallel::max_all(m_owner.data(), static_cast<int>(m_owner.size()));
  for (std::size_t m = 0; m < m_points.size(); ++m) {
    if (m_owner[m] <= -1e9) {
      throw core::InputError(fmt::format("{}: point ({}, {}, {}) lies outside the grid (or only in holes)", m_what,
                                         m_points[m].x(), m_points[m].y(), m_points[m].z()));
    }
  }
}

Probes::Probes(const config::CaseConfig& c, const FlowSystem& f, TimeSeries& series)
    : m_c(c), m_dir(series.out_dir()) {
  const Locator s = f.locator();
  const bool relocate = f.relocate_samples();
  for (const auto& line : c.output.lines) {
    const flow::Vec3 a(line.start[0], line.start[1], line.start[2]), b(line.end[0], line.end[1], line.end[2]);
    std::vector<flow::Vec3> pts;
    for (std::int64_t m = 0; m < line.points; ++m) pts.push_back(a + (b - a) * (double(m) / double(line.points - 1)));
    m_lines.emplace_back(s, pts, fmt::format("output line '{}'", line.name), relocate);
  }
  std::vector<flow::Vec3> pts;
  for (const auto& p : c.output.probes) pts.emplace_back(p.point[0], p.point[1], p.point[2]);
  if (pts.empty()) return;
  m_probes = std::make_unique<Sampler>(s, pts, "output.probes", relocate);
  m_probe_csv = series.open("probes.csv", {"step", "t", "probe", "s", "x", "y", "z", "p", "u", "v", "w"},
                            std::string("freeflight point probes (probe = index in output.probes), ") + kSampleUnits);
}

void Probes::write(const FlowSystem& f, std::int64_t step, double t, bool tag) {
  const bool root = parallel::world_rank() == 0;
  if (m_probes) {
    const auto q = m_probes->sample(f);
    if (root) {
      for (std::size_t m = 0; m < q.size(); ++m) {
        const auto& x = m_probes->points()[m];
        m_probe_csv->row({double(step), t, double(m), 0.0, x.x(), x.y(), x.z(), q[m][0], q[m][1], q[m][2], q[m][3]});
      }
      m_probe_csv->flush();
    }
  }
  if (m_lines.empty()) return;
  const std::string dir = (std::filesystem::path(m_dir) / "lines").string();
  if (root) core::ensure_directory(dir);
  for (std::size_t l = 0; l < m_lines.size(); ++l) {
    const auto q = m_lines[l].sample(f);
    if (!root) continue;
    const std::string& name = m_c.output.lines[l].name;
    const std::string file = tag ? fmt::format("{}_step{:06}", name, step) : name;
    io::CsvWriter csv((std::filesystem::path(dir) / (file + ".csv")).string(), {"s", "x", "y", "z", "p", "u", "v", "w"},
                      std::string("freeflight line probe, ") + kSampleUnits);
    const auto& pts = m_lines[l].points();
    for (std::size_t m = 0; m < pts.size(); ++m) {
      csv.row({(pts[m] - pts.front()).norm(), pts[m].x(), pts[m].y(), pts[m].z(), q[m][0], q[m][1], q[m][2], q[m][3]});
    }
    csv.flush();
    if (!tag) core::logger().info("line '{}' written to {}", name, csv.path());
  }
}

}  // namespace freeflight::app

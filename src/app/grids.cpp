#include "freeflight/app/grids.hpp"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <numbers>

#include "freeflight/app/setup.hpp"
#include "freeflight/config/derived.hpp"
#include "freeflight/config/options.hpp"
#include "freeflight/core/error.hpp"
#include "freeflight/grid/generators.hpp"
#include "freeflight/kinematics/geometry.hpp"
#include "freeflight/grid/plot3d.hpp"

namespace freeflight::app {
namespace {


grid::Dims dims_of(const config::BlockConfig& b) {
  const auto& n = *b.dims;
  return {static_cast<int>(n[0]), static_cast<int>(n[1]), static_cast<int>(n[2])};
}

}  // namespace

void mirror_y(grid::Block& b) {
  grid::Block out(b.name(), b.dims(), b.ghosts());
  out.periodic() = b.periodic();
  const int g = b.ghosts(), ni = b.dims().ni;
  for (int k = -g; k < b.dims().nk + g; ++k)
    for (int j = -g; j < b.dims().nj + g; ++j)
      for (int i = -g; i < ni + g; ++i) {
        const core::Vec3 p = b.point(ni - 1 - i, j, k);
        out.set_point(i, j, k, {p.x(), -p.y(), p.z()});
      }
  b = std::move(out);
}

void transform(grid::Block& b, const core::Mat3& R, const core::Vec3& p) {
  for (std::size_t n = 0; n < b.size(); ++n) {
    const core::Vec3 x = R * core::Vec3(b.x()[n], b.y()[n], b.z()[n]) + p;
    b.x()[n] = x.x(), b.y()[n] = x.y(), b.z()[n] = x.z();
  }
}

std::vector<grid::Block> build_grids(const config::CaseConfig& c, const config::Derived& d, const std::string& case_dir) {
  std::vector<grid::Block> blocks;
  if (!c.grid) return blocks;
  const int g = static_cast<int>(c.grid->ghost_layers);
  const bool flier = config::case_type(c) == config::CaseType::kFlier;
  // Flier geometry in reference lengths (the mean chord).
  const double c_m = flier ? *c.flier->mean_chord : 1.0;
  const double unit = flier ? planform_unit(c) / c_m : 1.0;  // L_w in L_ref
  kinematics::FlierPose::Global pose;
  if (flier) {
    pose = make_flier_pose(c, d).global(c.time.start, initial_cm_frame(c));
  }
  for (std::size_t n = 0; n < c.grid->blocks.size(); ++n) {
    const config::BlockConfig& bc = c.grid->blocks[n];
    const std::string what = fmt::format("grid.blocks[{}] ('{}')", n, bc.name);
    grid::Block b;
    const config::Generator gen = config::generator(bc);
    if (gen == config::Generator::kCartesian) {
      const auto& cg = *bc.cartesian;
      std::array<std::vector<double>, 3> axes;
      const char* names = "xyz";
      for (int a = 0; a < 3; ++a) {
        std::optional<double> lo, hi;
        if (cg.uniform_min) lo = (*cg.uniform_min)[a], hi = (*cg.uniform_max)[a];
        axes[a] = grid::stretched_axis(static_cast<int>((*bc.dims)[a]), cg.extent_min[a], cg.extent_max[a], lo, hi,
                                       cg.max_stretch_ratio, fmt::format("{} axis {}", what, names[a]));
        if (cg.wall_clustering[a] > 0) {
          const double cl = cg.wall_clustering[a], a0 = cg.extent_min[a], a1 = cg.extent_max[a];
          const int np = static_cast<int>(axes[a].size());
          for (int m = 0; m < np; ++m) {
            const double s01 = double(m) / (np - 1);
            axes[a][m] = a0 + (a1 - a0) * 0.5 * (1.0 + std::tanh(cl * (s01 - 0.5)) / std::tanh(0.5 * cl));
          }
        }
      }
      // A fixed Cartesian block (a background) is held as its grid lines: every rank keeps three lines
      // instead of its points and metrics (grid::Block::lines_only); the tiles that solve it get arrays.
      b = config::held_as_lines(bc) ? grid::Block::from_lines(bc.name, axes, g) : grid::make_cartesian(bc.name, axes, g);
    } else if (gen == config::Generator::kSphere) {
      const auto& s = *bc.sphere;
      b = grid::make_sphere(bc.name, dims_of(bc), g, s.radius, s.outer_radius, s.wall_spacing,
                            {s.wake_clustering[0], s.wake_clustering[1]});
    } else if (gen == config::Generator::kBody) {
      const auto& s = *bc.body;
      b = grid::make_tube_grid(bc.name, dims_of(bc), g, grid::fly_body_shape(unit, config::body_shape(s) == config::BodyShape::kEllipsoid),
                               s.wall_spacing, s.outer_distance);
    } else if (gen == config::Generator::kWing) {
      const auto& s = *bc.wing;
      static const double tip = kinematics::MaedaPlanform().tip();
      const double wing_unit = s.length ? *s.length / tip : unit;  // L_w in L_ref
      b = grid::make_tube_grid(bc.name, dims_of(bc), g, grid::fly_wing_shape(wing_unit, s.thickness), s.wall_spacing,
                               s.outer_distance);
      if (config::wing_side(s) == config::WingSide::kLeft) mirror_y(b);
    } else if (gen == config::Generator::kPlot3d) {
      const auto& s = *bc.plot3d;
      const std::filesystem::path p = std::filesystem::path(s.file).is_absolute()
                                          ? std::filesystem::path(s.file)
                                          : std::filesystem::path(case_dir) / s.file;
      auto read = grid::read_plot3d(p.string(), config::plot3d_format(s) == config::Plot3dFormat::kBinary, g);
      if (s.block >= static_cast<std::int64_t>(read.size())) {
        throw core::InputError(fmt::format("{}: the Plot3D file '{}' has {} blocks, no block {}", what, p.string(),
                                           read.size(), s.block));
      }
      b = std::move(read[static_cast<std::size_t>(s.block)]);
      if (bc.dims && !(dims_of(bc) == b.dims())) {
        throw core::InputError(fmt::format("{}: dims [{}, {}, {}] differ from the Plot3D block's {} x {} x {}", what,
                                           (*bc.dims)[0], (*bc.dims)[1], (*bc.dims)[2], b.dims().ni, b.dims().nj,
                                           b.dims().nk));
      }
      grid::Block named(bc.name, b.dims(), g);
      named.periodic() = b.periodic();
      named.x() = b.x(), named.y() = b.y(), named.z() = b.z();
      b = std::move(named);
    }
    // Body and wing blocks are generated in their own frames: place them by the flier's pose.
    const config::Attachment att = config::attachment(bc);
    if (flier && att != config::Attachment::kNone) {
      const kinematics::FrameMotion& f = att == config::Attachment::kBody        ? pose.body
                                         : att == config::Attachment::kRightWing ? pose.right_wing
                                                                                 : pose.left_wing;
      transform(b, f.R, f.p / c_m);
    }
    b.compute_metrics();
    blocks.push_back(std::move(b));
  }
  return blocks;
}

std::vector<grid::Quality> check_grids(const config::CaseConfig& c, const config::Derived& d,
                                       const std::vector<grid::Block>& blocks) {
  std::vector<grid::Quality> out;
  for (std::size_t n = 0; n < blocks.size(); ++n) {
    const bool wall = config::boundary_type(c.grid->blocks[n].boundaries.kmin) == config::BoundaryType::kWall;
    out.push_back(grid::assess(blocks[n], wall, d.reynolds));
    grid::require_positive_volumes(blocks[n], out.back());
  }
  return out;
}

}  // namespace freeflight::app

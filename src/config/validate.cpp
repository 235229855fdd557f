// Cross-field checks of a parsed case, and the defaults that depend on other keys.
#include <Eigen/Dense>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "freeflight/config/loader.hpp"

namespace freeflight::config {
namespace {

/// Sections a case type needs, may have, or must not have.
void check_sections(CaseConfig& c, Diagnostics& d) {
  const std::string& type = c.case_.type;
  const std::string at = "case.type";
  auto need = [&](bool present, const char* section) {
    if (!present) d.error(at, fmt::format("case.type is '{}': the case needs a '{}:' section", type, section));
  };
  auto forbid = [&](bool present, const char* section, const char* why) {
    if (present) d.error(section, fmt::format("'{}:' does not belong in a '{}' case ({})", section, type, why));
  };
  if (type == "flier") {
    need(c.flier.has_value(), "flier");
    need(c.kinematics.has_value(), "kinematics");
    need(c.grid.has_value(), "grid");
    need(!c.phases.empty(), "phases");
    if (!c.flow) c.flow.emplace();
    if (!c.dynamics) c.dynamics.emplace();
  } else if (type == "rigid_body") {
    need(c.flier.has_value(), "flier");
    forbid(c.grid.has_value(), "grid", "a rigid_body case has no fluid");
    forbid(c.flow.has_value(), "flow", "a rigid_body case has no fluid");
    forbid(c.kinematics.has_value(), "kinematics", "a rigid_body case has no wings");
    forbid(!c.phases.empty(), "phases", "phases are for flier cases");
    if (!c.dynamics) c.dynamics.emplace();
  } else if (type == "flow") {
    need(c.grid.has_value(), "grid");
    forbid(c.flier.has_value(), "flier", "a flow case has no flier");
    forbid(c.kinematics.has_value(), "kinematics", "a flow case has no flier");
    forbid(c.dynamics.has_value(), "dynamics", "a flow case has no rigid body");
    forbid(!c.phases.empty(), "phases", "phases are for flier cases");
    if (!c.flow) c.flow.emplace();
  } else if (type == "solid") {
    need(c.solid.has_value(), "solid");
    need(c.grid.has_value(), "grid");
    forbid(c.flier.has_value(), "flier", "a solid case has its mass from 'solid:'");
    forbid(c.kinematics.has_value(), "kinematics", "a solid case has no wings");
    forbid(!c.phases.empty(), "phases", "phases are for flier cases");
    if (!c.flow) c.flow.emplace();
    if (!c.dynamics) c.dynamics.emplace();
  }
  if (type != "solid") forbid(c.solid.has_value(), "solid", "'solid:' is for solid cases");
}

void check_fluid(const CaseConfig& c, Diagnostics& d) {
  if (c.case_.type == "flow" && !c.fluid.reynolds) {
    d.error("fluid", "a 'flow' case is non-dimensional: give fluid.reynolds (Re = U L / nu)");
  }
  if (c.case_.type != "flow" && c.fluid.reynolds) {
    d.error("fluid.reynolds",
            fmt::format("fluid.reynolds is only for 'flow' cases; a '{}' case derives Re from its flier or solid and "
                        "fluid.kinematic_viscosity: remove it",
                        c.case_.type));
  }
}

/// The number of steps that time.dt gives (before it is rounded to an integer): it must be at least one
/// and at most kMaxSteps; time.steps, when given, is the count and has its own range.
void check_step_count(const CaseConfig& c, Diagnostics& d) {
  constexpr double kMaxSteps = 1e9;
  const TimeConfig& t = c.time;
  if (t.steps || !t.dt || !(*t.dt > 0)) return;
  double span = 0.0;
  std::string what;
  if (c.case_.type == "flier") {
    if (c.phases.empty() || !c.kinematics || !(c.kinematics->frequency > 0)) return;
    span = static_cast<double>(c.phases.back().until_cycle) / c.kinematics->frequency - t.start;
    what = "the phases' end";
  } else {
    if (!t.end || *t.end <= t.start) return;
    span = *t.end - t.start;
    what = "time.end";
  }
  const double n = span / *t.dt;
  if (!std::isfinite(n) || n > kMaxSteps) {
    d.error("time.dt", fmt::format("time.dt = {:.6g} makes {:.3g} steps from time.start to {}: at most {:.0e}", *t.dt, n,
                                   what, kMaxSteps));
  } else if (std::llround(n) < 1) {
    d.error("time.dt", fmt::format("time.dt = {:.6g} is longer than the run ({:.6g} from time.start to {}): no step to "
                                   "take",
                                   *t.dt, span, what));
  }
}

void check_time(const CaseConfig& c, Diagnostics& d) {
  const TimeConfig& t = c.time;
  const std::string& type = c.case_.type;
  if (t.mode == "steady") {
    if (type != "flow") d.error("time.mode", fmt::format("time.mode 'steady' is only for 'flow' cases, not '{}'", type));
    if (t.dt) {
      d.error("time.dt", "time.dt is for unsteady runs: a steady run iterates in pseudo-time to "
                         "flow.steady_tolerance; remove time.dt or set time.mode: unsteady");
    }
    return;
  }
  if (type == "flier") {
    if (t.dt.has_value() == t.steps_per_cycle.has_value()) {
      d.error("time", "a flier case gives exactly one of time.dt and time.steps_per_cycle");
    }
    if (t.end) d.error("time.end", "a flier run ends with its last phase: remove time.end (time.steps shortens a run)");
  } else {
    if (t.steps_per_cycle) d.error("time.steps_per_cycle", "time.steps_per_cycle is for flier cases: give time.dt");
    if (!t.dt) d.error("time", fmt::format("an unsteady '{}' case needs time.dt", type));
    if (!t.end && !t.steps) d.error("time", "give the run length as time.end or time.steps");
    if (t.end && *t.end <= t.start) {
      d.error("time.end", fmt::format("time.end = {} must be after time.start = {}", *t.end, t.start));
    }
  }
  check_step_count(c, d);
}

void check_flier(const CaseConfig& c, Diagnostics& d) {
  if (!c.flier) return;
  const FlierConfig& f = *c.flier;
  if (c.case_.type == "flier") {
    if (!f.mean_chord) d.error("flier", "a flier case needs flier.mean_chord (m), the reference length");
    if (!f.wing_length) d.error("flier", "a flier case needs flier.wing_length (m)");
  }
  if (f.inertia_tensor) {
    const Mat3& m = *f.inertia_tensor;
    Eigen::Matrix3d J;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) J(i, j) = m[i][j];
    const double scale = J.cwiseAbs().maxCoeff();
    if (!((J - J.transpose()).cwiseAbs().maxCoeff() <= 1e-12 * scale)) {
      d.error("flier.inertia_tensor", "flier.inertia_tensor must be symmetric");
    } else if (Eigen::LLT<Eigen::Matrix3d>(J).info() != Eigen::Success || !(scale > 0)) {
      d.error("flier.inertia_tensor", "flier.inertia_tensor must be positive definite");
    }
  }
  for (int i = 0; i < 3; ++i) {  // principal moments of a body: each at most the sum of the other two
    const double others = f.inertia[(i + 1) % 3] + f.inertia[(i + 2) % 3];
    if (f.inertia[i] > others * (1.0 + 1e-12)) {
      d.error("flier.inertia", fmt::format("flier.inertia = [{}, {}, {}]: a body's principal moments satisfy the "
                                           "triangle inequality, but moment {} ({}) exceeds the sum of the other two ({})",
                                           f.inertia[0], f.inertia[1], f.inertia[2], i, f.inertia[i], others));
    }
  }
  if (f.wing_mass && !f.body_mass && !(2.0 * *f.wing_mass < f.mass)) {
    d.error("flier.wing_mass", fmt::format("2 flier.wing_mass = {} kg must be less than flier.mass = {} kg",
                                           2.0 * *f.wing_mass, f.mass));
  }
  if (f.body_mass) {
    if (*f.body_mass >= f.mass) {
      d.error("flier.body_mass", fmt::format("flier.body_mass = {} kg must be less than flier.mass = {} kg",
                                             *f.body_mass, f.mass));
    } else if (f.wing_mass) {
      const double total = *f.body_mass + 2.0 * *f.wing_mass;
      if (std::abs(total - f.mass) > 1e-9 * f.mass) {
        d.error("flier.wing_mass",
                fmt::format("body_mass + 2 wing_mass = {} kg, but flier.mass = {} kg: they must agree", total, f.mass));
      }
    }
  }
}

void check_series(const FourierSeries& s, const std::string& path, Diagnostics& d) {
  if (s.a.size() != s.b.size()) {
    d.error(path, fmt::format("{}: a has {} coefficients and b has {}: they must match", path, s.a.size(), s.b.size()));
  } else if (!s.b.empty() && s.b[0] != 0.0) {
    d.error(path + ".b", fmt::format("{}.b[0] must be 0 (there is no constant sine term)", path));
  }
}

/// The schedule rows must tile cycles 1..N in order; a flier's phases must lie within them.
void check_kinematics(CaseConfig& c, Diagnostics& d) {
  if (!c.kinematics) return;
  KinematicsConfig& k = *c.kinematics;
  check_series(k.fourier.positional, "kinematics.fourier.positional", d);
  check_series(k.fourier.elevation, "kinematics.fourier.elevation", d);
  check_series(k.fourier.feathering, "kinematics.fourier.feathering", d);
  if (k.waveform == "berman_wang" && !k.berman_wang) k.berman_wang.emplace();
  std::int64_t next = 1;
  for (std::size_t i = 0; i < k.schedule.size(); ++i) {
    const auto& row = k.schedule[i];
    const std::string path = fmt::format("kinematics.schedule[{}].cycles", i);
    if (row.cycles[1] < row.cycles[0]) {
      d.error(path, fmt::format("{} = [{}, {}]: the last cycle comes before the first", path, row.cycles[0], row.cycles[1]));
      return;
    }
    if (row.cycles[0] != next) {
      d.error(path, fmt::format("{} starts at cycle {}, but the rows before end at cycle {}: rows must follow each "
                                "other without gap or overlap, from cycle 1",
                                path, row.cycles[0], next - 1));
      return;
    }
    next = row.cycles[1] + 1;
  }
  const std::int64_t last = next - 1;
  if (!c.phases.empty() && c.phases.back().until_cycle > last) {
    d.error("kinematics.schedule",
            fmt::format("the schedule covers cycles 1..{}, but the last phase runs until cycle {}", last,
                        c.phases.back().until_cycle));
  }
}

void check_phases(const CaseConfig& c, Diagnostics& d) {
  std::set<std::string> names;
  std::int64_t previous = 0;
  for (std::size_t i = 0; i < c.phases.size(); ++i) {
    const auto& p = c.phases[i];
    const std::string path = fmt::format("phases[{}]", i);
    if (!names.insert(p.name).second) d.error(path + ".name", fmt::format("phase name '{}' is used twice", p.name));
    if (p.until_cycle <= previous) {
      d.error(path + ".until_cycle", fmt::format("{}.until_cycle = {} must be after the previous phase's end ({})", path,
                                                 p.until_cycle, previous));
    }
    previous = p.until_cycle;
  }
}

/// A solid's flow units need a speed: the gravitational one vanishes for a neutrally buoyant solid or no gravity.
void check_solid(const CaseConfig& c, Diagnostics& d) {
  if (!c.solid || c.solid->reference_speed || !(c.solid->diameter > 0) || !(c.solid->density > 0)) return;
  const SolidConfig& s = *c.solid;
  if (!(std::abs(s.density / c.fluid.density - 1.0) * s.gravity > 0)) {
    d.error("solid.reference_speed",
            fmt::format("the solid's gravitational speed sqrt(|rho_s/rho - 1| g D) is 0 (solid.density = {} kg/m^3, "
                        "fluid.density = {} kg/m^3, solid.gravity = {} m/s^2): give solid.reference_speed (m/s)",
                        s.density, c.fluid.density, s.gravity));
  }
}

void check_control_bounds(const ControlConfig& o, Diagnostics& d) {
  const std::pair<const char*, const std::array<double, 2>*> pairs[] = {
      {"control.amplitude_bounds_deg", &o.amplitude_bounds_deg},
      {"control.mean_positional_bounds_deg", &o.mean_positional_bounds_deg},
      {"control.aspa_bounds_deg", &o.aspa_bounds_deg},
      {"control.stroke_extremes_deg", &o.stroke_extremes_deg}};
  for (const auto& [key, b] : pairs) {
    if ((*b)[0] >= (*b)[1]) d.error(key, fmt::format("the lower bound {} is not below the upper {}", (*b)[0], (*b)[1]));
  }
  const double span = o.stroke_extremes_deg[1] - o.stroke_extremes_deg[0];
  if (span > 0.0 && span < o.amplitude_bounds_deg[0]) {
    d.error("control.stroke_extremes_deg",
            fmt::format("spans {} deg, less than the smallest amplitude allowed ({} deg, control.amplitude_bounds_deg)",
                        span, o.amplitude_bounds_deg[0]));
  }
}

void check_dynamics(const CaseConfig& c, Diagnostics& d) {
  if (!c.dynamics) return;
  const DynamicsConfig& dy = *c.dynamics;
  if (c.case_.type == "solid" && dy.aerodynamics != "cfd") {
    d.error("dynamics.aerodynamics", "a solid case moves in the flow solver's fluid: dynamics.aerodynamics is 'cfd'");
  }
  if (c.case_.type == "rigid_body" && dy.aerodynamics == "cfd") {
    d.error("dynamics.aerodynamics",
            "a rigid_body case has no fluid: set dynamics.aerodynamics to 'none' or 'constant'");
  }
  if (c.control && c.control->mode != "none") {
    if (c.case_.type != "flier") d.error("control.mode", "a controller needs a flier case");
    else if (dy.aerodynamics != "quasi_steady" && dy.aerodynamics != "cfd")
      d.error("control.mode", "the controller sets the wings of the quasi-steady model or of the CFD: set "
                              "dynamics.aerodynamics to quasi_steady or cfd");
    if (!c.control->trim.empty() && c.control->trim.size() != 3)
      d.error("control.trim", "give all three of [amplitude, mean_positional, aspa], or none");
    check_control_bounds(*c.control, d);
  }
  if (dy.disturbance.duration > 0 && dy.aerodynamics == "cfd") {
    d.error("dynamics.disturbance", "a disturbance is applied in rigid-body and quasi-steady runs; with the CFD it is "
                                    "not built yet");
  }
  if (c.case_.type != "flier" && dy.aerodynamics == "quasi_steady") {
    d.error("dynamics.aerodynamics", "the quasi-steady model needs a flier's wings: set case.type to 'flier'");
  }
  std::set<std::string> seen;
  for (std::size_t i = 0; i < dy.frozen.size(); ++i) {
    if (!seen.insert(dy.frozen[i]).second) {
      d.error(fmt::format("dynamics.frozen[{}]", i), fmt::format("'{}' is listed twice in dynamics.frozen", dy.frozen[i]));
    }
  }
}

void check_grid(CaseConfig& c, Diagnostics& d) {
  if (!c.grid) return;
  std::set<std::string> names;
  for (std::size_t i = 0; i < c.grid->blocks.size(); ++i) {
    BlockConfig& b = c.grid->blocks[i];
    const std::string path = fmt::format("grid.blocks[{}]", i);
    if (!names.insert(b.name).second) d.error(path + ".name", fmt::format("block name '{}' is used twice", b.name));
    if (b.generator != "plot3d" && !b.dims) {
      d.error(path, fmt::format("{} (block '{}') needs dims: [ni, nj, nk]", path, b.name));
    }
    const std::pair<const char*, bool> sections[] = {{"cartesian", b.cartesian.has_value()},
                                                    {"sphere", b.sphere.has_value()},
                                                    {"body", b.body.has_value()},
                                                    {"wing", b.wing.has_value()},
                                                    {"plot3d", b.plot3d.has_value()}};
    for (const auto& [name, present] : sections) {
      if (present && b.generator != name) {
        d.error(fmt::format("{}.{}", path, name),
                fmt::format("block '{}' has a '{}:' section, but its generator is '{}'", b.name, name, b.generator));
      }
    }
    if (b.generator == "cartesian") {
      if (!b.cartesian) {
        d.error(path, fmt::format("block '{}' (generator cartesian) needs a 'cartesian:' section with its extents", b.name));
      } else {
        const CartesianGenerator& g = *b.cartesian;
        for (int a = 0; a < 3; ++a) {
          if (!(g.extent_min[a] < g.extent_max[a])) {
            d.error(path + ".cartesian.extent_max",
                    fmt::format("block '{}': extent_max[{}] = {} must exceed extent_min[{}] = {}", b.name, a,
                                g.extent_max[a], a, g.extent_min[a]));
          }
        }
        if (g.uniform_min && (g.wall_clustering[0] > 0 || g.wall_clustering[1] > 0 || g.wall_clustering[2] > 0)) {
          d.error(path + ".cartesian.wall_clustering",
                  fmt::format("block '{}': wall_clustering and a uniform core exclude each other", b.name));
        }
        if (g.uniform_min.has_value() != g.uniform_max.has_value()) {
          d.error(path + ".cartesian", fmt::format("block '{}': give both uniform_min and uniform_max, or neither", b.name));
        } else if (g.uniform_min) {
          for (int a = 0; a < 3; ++a) {
            const double lo = (*g.uniform_min)[a], hi = (*g.uniform_max)[a];
            if (!(g.extent_min[a] <= lo && lo < hi && hi <= g.extent_max[a])) {
              d.error(path + ".cartesian.uniform_min",
                      fmt::format("block '{}': the uniform core [{}, {}] on axis {} must lie inside the extent [{}, {}]",
                                  b.name, lo, hi, a, g.extent_min[a], g.extent_max[a]));
            }
          }
        }
      }
    }
    if (b.motion && c.case_.type != "flow") {
      d.error(path + ".motion", fmt::format("block '{}': a prescribed motion is for 'flow' cases (fliers move their "
                                            "blocks with attached_to)", b.name));
    }
    if (b.motion && c.time.mode == "steady") {
      d.error(path + ".motion", fmt::format("block '{}': a moving block needs time.mode unsteady", b.name));
    }
    const bool body_fitted = b.generator == "sphere" || b.generator == "body" || b.generator == "wing";
    if (body_fitted && b.dims && (*b.dims)[2] < 3) {
      d.error(path + ".dims", fmt::format("block '{}': a body-fitted block needs at least 3 points in k (the wall, one "
                                          "inner point and the outer boundary), not {}",
                                          b.name, (*b.dims)[2]));
    }
    if (b.generator == "plot3d" && !b.plot3d) {
      d.error(path, fmt::format("block '{}' (generator plot3d) needs a 'plot3d:' section naming the file", b.name));
    }
    if (b.generator == "sphere" && !b.sphere) b.sphere.emplace();
    if (b.generator == "body" && !b.body) b.body.emplace();
    if (b.generator == "wing" && !b.wing) b.wing.emplace();
    const auto [spacing, span] = b.sphere  ? std::pair{b.sphere->wall_spacing, b.sphere->outer_radius - b.sphere->radius}
                                 : b.body  ? std::pair{b.body->wall_spacing, b.body->outer_distance}
                                 : b.wing  ? std::pair{b.wing->wall_spacing, b.wing->outer_distance}
                                           : std::pair{0.0, 0.0};
    if (body_fitted && b.dims && (*b.dims)[2] >= 3 && span > 0 &&
        spacing * static_cast<double>((*b.dims)[2] - 1) > span * (1.0 + 1e-12)) {
      d.error(path + "." + b.generator + ".wall_spacing",
              fmt::format("block '{}': wall_spacing = {} is larger than the uniform spacing {} (the outer distance {} "
                          "over {} cells): the first cell cannot be that thick; give a smaller wall_spacing or fewer "
                          "points in k",
                          b.name, spacing, span / static_cast<double>((*b.dims)[2] - 1), span, (*b.dims)[2] - 1));
    }
    if (b.sphere && !(b.sphere->outer_radius > b.sphere->radius)) {
      d.error(path + ".sphere.outer_radius", fmt::format("block '{}': outer_radius must exceed radius", b.name));
    }
    if (b.generator == "body" && c.case_.type != "flier") {
      d.error(path + ".generator", fmt::format("block '{}': the 'body' generator makes a fruit-fly body and needs a "
                                               "flier case (its size comes from the flier)", b.name));
    }
    if (b.generator == "wing" && c.case_.type != "flier" && !b.wing->length) {
      d.error(path + ".wing.length", fmt::format("block '{}': a wing outside a flier case needs wing.length (the wing "
                                                 "length in reference lengths; a flier case takes it from the flier)",
                                                 b.name));
    }
    if (b.generator == "wing" && c.case_.type == "flier" && b.wing->length) {
      d.error(path + ".wing.length", fmt::format("block '{}': a flier's wing takes its length from flier.wing_length "
                                                 "and flier.mean_chord; remove wing.length", b.name));
    }
    if (c.case_.type != "flier" && b.attached_to != "none" && b.attached_to != "body") {
      d.error(path + ".attached_to", fmt::format("block '{}': a {} case has no wings to attach to", b.name, c.case_.type));
    }
  }
}

void check_output(CaseConfig& c, Diagnostics& d) {
  OutputConfig& o = c.output;
  if (o.directory.empty()) o.directory = "output/" + c.case_.name;
  if (o.snapshots.every_cycles > 0 && c.case_.type != "flier") {
    d.error("output.snapshots.every_cycles", "output.snapshots.every_cycles is for flier cases: use every_steps");
  }
  std::set<std::string> names;
  for (std::size_t i = 0; i < o.probes.size(); ++i) {
    if (!names.insert(o.probes[i].name).second) {
      d.error(fmt::format("output.probes[{}].name", i), fmt::format("probe name '{}' is used twice", o.probes[i].name));
    }
  }
  names.clear();
  for (std::size_t i = 0; i < o.lines.size(); ++i) {
    if (!names.insert(o.lines[i].name).second) {
      d.error(fmt::format("output.lines[{}].name", i), fmt::format("line name '{}' is used twice", o.lines[i].name));
    }
  }
}

}  // namespace

void validate(CaseConfig& config, Diagnostics& diagnostics) {
  check_sections(config, diagnostics);
  check_fluid(config, diagnostics);
  check_time(config, diagnostics);
  check_flier(config, diagnostics);
  check_phases(config, diagnostics);
  check_kinematics(config, diagnostics);
  check_dynamics(config, diagnostics);
  check_solid(config, diagnostics);
  check_grid(config, diagnostics);
  check_output(config, diagnostics);
}

}  // namespace freeflight::config

#include "freeflight/config/derived.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "freeflight/core/error.hpp"

namespace freeflight::config {

bool held_as_lines(const BlockConfig& b) {
  return b.generator == "cartesian" && b.attached_to == "none" && !b.motion;
}

namespace {

constexpr double kMaxSteps = 1e9;

/// What makes a derived quantity unusable, naming the keys it comes from; empty when all are usable.
std::vector<std::string> out_of_range(const CaseConfig& c, const Derived& d, double span_steps) {
  std::vector<std::string> bad;
  auto within = [](double v, double lo, double hi) { return std::isfinite(v) && v >= lo && v <= hi; };
  if (!(span_steps <= kMaxSteps)) {  // also NaN
    bad.push_back(fmt::format("time.dt / time.steps_per_cycle: the run would take {:.3g} steps (at most {:.0e}: a "
                              "larger time step or a shorter run)",
                              span_steps, kMaxSteps));
  }
  if (!std::isfinite(d.dt_case) || !std::isfinite(d.end_time)) {
    bad.push_back(fmt::format("time.dt: the time step {:.3g} and the run's end {:.3g} must be finite", d.dt_case,
                              d.end_time));
  }
  if (d.reynolds != 0.0 && !within(d.reynolds, 1e-3, 1e8)) {
    bad.push_back(fmt::format("fluid: the Reynolds number {:.3g} is outside [1e-3, 1e8] (fluid.kinematic_viscosity, "
                              "the reference length and speed)",
                              d.reynolds));
  }
  if (c.case_.type == "flier" && d.u_ref > 0.0) {
    if (!within(d.mass_nd, 1e-9, 1e12)) {
      bad.push_back(fmt::format("flier.mass: M / (rho c_m^3) = {:.3g} is outside [1e-9, 1e12]", d.mass_nd));
    }
    for (int i = 0; i < 3; ++i)
      if (!within(d.inertia_nd[i], 1e-9, 1e12)) {
        bad.push_back(fmt::format("flier.inertia[{}]: J / (rho c_m^5) = {:.3g} is outside [1e-9, 1e12]", i,
                                  d.inertia_nd[i]));
      }
    if (!within(d.gravity_nd, 0.0, 1e12)) {
      bad.push_back(fmt::format("flier.gravity: g c_m / u_ref^2 = {:.3g} is outside [0, 1e12]", d.gravity_nd));
    }
  }
  return bad;
}

}  // namespace

Derived derive(const CaseConfig& c) {
  Derived d;
  double span_steps = 0.0;  // the run's length in steps before rounding (checked before it is rounded)
  const std::string& type = c.case_.type;
  if (type == "flier" && c.flier && c.flier->mean_chord && c.flier->wing_length && c.kinematics &&
      !c.kinematics->schedule.empty()) {
    const FlierConfig& f = *c.flier;
    const KinematicsConfig& k = *c.kinematics;
    d.amplitude_rad = k.schedule.front().amplitude * std::numbers::pi / 180.0;
    const double L = *f.mean_chord, rho = c.fluid.density;
    d.u_ref = 2.0 * d.amplitude_rad * *f.wing_length * k.frequency;
    d.reynolds = L * d.u_ref / c.fluid.kinematic_viscosity;
    d.reduced_frequency = std::numbers::pi * k.frequency * L / d.u_ref;
    d.period = 1.0 / k.frequency;
    d.t_ref = L / d.u_ref;
    d.mass_nd = f.mass / (rho * L * L * L);
    for (int i = 0; i < 3; ++i) d.inertia_nd[i] = f.inertia[i] / (rho * std::pow(L, 5));
    d.gravity_nd = f.gravity * L / (d.u_ref * d.u_ref);
    d.dt_case = c.time.dt ? *c.time.dt : d.period / static_cast<double>(c.time.steps_per_cycle.value_or(1));
    d.dt_flow = d.dt_case / d.t_ref;
    const double end_cycle = c.phases.empty() ? 0.0 : static_cast<double>(c.phases.back().until_cycle);
    const double span = end_cycle * d.period - c.time.start;
    span_steps = c.time.steps ? static_cast<double>(*c.time.steps) : std::max(0.0, span) / d.dt_case;
    d.steps = span_steps <= kMaxSteps ? (c.time.steps ? *c.time.steps : static_cast<std::int64_t>(std::llround(span_steps)))
                                      : 0;
    d.end_time = c.time.start + static_cast<double>(d.steps) * d.dt_case;
    d.cycles = d.end_time / d.period;
  } else if (c.time.mode == "unsteady" && c.time.dt) {
    d.dt_case = *c.time.dt;
    d.dt_flow = d.dt_case;
    if (type == "solid" && c.solid && c.solid->diameter > 0 && c.solid->density > 0) {
      const SolidConfig& s = *c.solid;
      const double L = s.diameter, rho = c.fluid.density;
      const double buoyant = std::abs(s.density / rho - 1.0) * s.gravity * L;
      d.u_ref = s.reference_speed ? *s.reference_speed : std::sqrt(buoyant);
      if (d.u_ref > 0) {
        d.reynolds = L * d.u_ref / c.fluid.kinematic_viscosity;
        d.t_ref = L / d.u_ref;
        d.dt_flow = d.dt_case / d.t_ref;
        d.gravity_nd = s.gravity * L / (d.u_ref * d.u_ref);
      }
      d.mass_nd = s.density / rho * std::numbers::pi / 6.0;
      for (double& j : d.inertia_nd) j = d.mass_nd / 10.0;
    }
    span_steps = c.time.steps ? static_cast<double>(*c.time.steps)
                              : (c.time.end.value_or(c.time.start) - c.time.start) / d.dt_case;
    d.steps = span_steps <= kMaxSteps ? (c.time.steps ? *c.time.steps : static_cast<std::int64_t>(std::llround(span_steps)))
                                      : 0;
    d.end_time = c.time.start + static_cast<double>(d.steps) * d.dt_case;
  }
  if (type == "flow" && c.fluid.reynolds) d.reynolds = *c.fluid.reynolds;
  if (c.grid) {
    const auto g = c.grid->ghost_layers;
    double on_lines = 0.0;  // points with ghosts of the blocks held as grid lines
    for (const auto& b : c.grid->blocks) {
      if (!b.dims) continue;
      const auto& n = *b.dims;
      d.grid_points += n[0] * n[1] * n[2];
      const std::int64_t with = (n[0] + 2 * g) * (n[1] + 2 * g) * (n[2] + 2 * g);
      d.grid_points_with_ghosts += with;
      if (held_as_lines(b)) on_lines += static_cast<double>(with);
    }
    const double with_ghosts = static_cast<double>(d.grid_points_with_ghosts);
    if (c.grid->blocks.size() > 1) {
      d.memory_bytes = with_ghosts * kTileDoublesPerPoint * sizeof(double);
      d.memory_bytes_every_rank = kEveryRankBaseBytes + on_lines * kLinesBytesPerPoint +
                                  (with_ghosts - on_lines) * kReplicatedDoublesPerPoint * sizeof(double);
      if (c.flow && c.flow->anderson_depth > 0) {
        // The mixer's 2 depth + 4 vectors of 4 unknowns per mixed point: every point, or with far tiles the
        // share that is not far (the fly's near tiles: 35% of its points).
        const double mixed = c.flow->far_tiles_every > 1 ? kAndersonNearShare : 1.0;
        d.memory_bytes += with_ghosts * mixed * 4.0 * static_cast<double>(2 * c.flow->anderson_depth + 4) * sizeof(double);
      }
    } else {
      d.memory_bytes = with_ghosts * kDoublesPerPoint * sizeof(double);
    }
  }
  if (const auto bad = out_of_range(c, d, span_steps); !bad.empty()) {
    std::string text = fmt::format("{} derived quantit{} of the case out of range:", bad.size(),
                                   bad.size() == 1 ? "y" : "ies");
    for (const auto& b : bad) text += "\n  " + b;
    throw core::InputError(text);
  }
  return d;
}

std::vector<std::string> describe(const CaseConfig& c, const Derived& d) {
  std::vector<std::string> lines;
  const std::string& type = c.case_.type;
  if (type == "flier" && d.u_ref > 0) {
    const FlierConfig& f = *c.flier;
    lines.push_back(fmt::format("reference velocity u_ref = 2*Phi*R*f = {:.3g} m/s ({:.6g}; Phi = {:.6g} deg of cycle 1)",
                                d.u_ref, d.u_ref, d.amplitude_rad * 180.0 / std::numbers::pi));
    lines.push_back(fmt::format("Reynolds number Re = c_m*u_ref/nu = {:.0f} ({:.6g})", d.reynolds, d.reynolds));
    lines.push_back(
        fmt::format("reduced frequency k = pi*f*c_m/u_ref = {:.2f} ({:.6g})", d.reduced_frequency, d.reduced_frequency));
    lines.push_back(fmt::format("reference length c_m = {:.6g} m, reference time t_ref = c_m/u_ref = {:.6g} s, "
                                "wingbeat period T = {:.6g} s = {:.6g} t_ref",
                                *f.mean_chord, d.t_ref, d.period, d.period / d.t_ref));
    lines.push_back(fmt::format("non-dimensional mass M/(rho*c_m^3) = {:.6g}", d.mass_nd));
    lines.push_back(fmt::format("non-dimensional inertia J/(rho*c_m^5) = [{:.6g}, {:.6g}, {:.6g}]", d.inertia_nd[0],
                                d.inertia_nd[1], d.inertia_nd[2]));
    lines.push_back(fmt::format("non-dimensional gravity g*c_m/u_ref^2 = {:.6g}", d.gravity_nd));
    lines.push_back(fmt::format("time step dt = {:.6g} s = {:.6g} t_ref = T/{:.6g}; {} steps to t/T = {:.6g}", d.dt_case,
                                d.dt_flow, d.period / d.dt_case, d.steps, d.cycles));
  } else if (type == "solid" && d.u_ref > 0) {
    const SolidConfig& s = *c.solid;
    lines.push_back(fmt::format("reference velocity u_ref = {:.4g} m/s ({}), reference length D = {:.6g} m, reference "
                                "time t_ref = D/u_ref = {:.6g} s",
                                d.u_ref, s.reference_speed ? "solid.reference_speed" : "sqrt(|rho_s/rho - 1| g D)",
                                s.diameter, d.t_ref));
    lines.push_back(fmt::format("Reynolds number Re = u_ref*D/nu = {:.4g}; density ratio rho_s/rho = {:.6g}; "
                                "non-dimensional gravity g*D/u_ref^2 = {:.6g}",
                                d.reynolds, s.density / c.fluid.density, d.gravity_nd));
    lines.push_back(fmt::format("time step dt = {:.6g} s = {:.6g} t_ref; {} steps from t = {:.6g} s to t = {:.6g} s",
                                d.dt_case, d.dt_flow, d.steps, c.time.start, d.end_time));
  } else if (c.time.mode == "steady") {
    lines.push_back(fmt::format("steady: up to {} pseudo-time iterations", c.flow ? c.flow->steady_max_iterations : 0));
  } else {
    lines.push_back(fmt::format("time step dt = {:.6g}{}; {} steps from t = {:.6g} to t = {:.6g}", d.dt_case,
                                type == "flow" ? "" : " s", d.steps, c.time.start, d.end_time));
  }
  if (type == "flow") lines.push_back(fmt::format("Reynolds number Re = {:.6g}", d.reynolds));
  if (type == "rigid_body" && c.flier) {
    const FlierConfig& f = *c.flier;
    lines.push_back(fmt::format("mass = {:.6g} kg, principal inertia = [{:.6g}, {:.6g}, {:.6g}] kg m^2, gravity = {:.6g} m/s^2",
                                f.mass, f.inertia[0], f.inertia[1], f.inertia[2], f.gravity));
  }
  if (c.grid) {
    lines.push_back(fmt::format("grid: {} blocks, {} points ({} with {} ghost layers)", c.grid->blocks.size(),
                                d.grid_points, d.grid_points_with_ghosts, c.grid->ghost_layers));
    if (d.memory_bytes_every_rank > 0) {
      lines.push_back(fmt::format(
          "memory estimate: {:.1f} MiB for the tiles' solvers over all ranks and {:.1f} MiB more on every rank (the "
          "blocks' geometry and the connectivity; {} doubles per point incl. ghosts for the tiles, on every rank {:.0f} "
          "MiB, {} bytes per point of a background held as grid lines and {} doubles per point of the other blocks, "
          "from the fly's measured peak; the final report gives the measured one per rank)",
          d.memory_bytes / (1024.0 * 1024.0), d.memory_bytes_every_rank / (1024.0 * 1024.0), kTileDoublesPerPoint,
          kEveryRankBaseBytes / (1024.0 * 1024.0), kLinesBytesPerPoint, kReplicatedDoublesPerPoint));
    } else {
      lines.push_back(fmt::format("memory estimate: {:.1f} MiB for the flow solver over all ranks ({} doubles per point "
                                  "incl. ghosts, from the fly's measured peak; the final report gives the measured one)",
                                  d.memory_bytes / (1024.0 * 1024.0), kDoublesPerPoint));
    }
  }
  return lines;
}

}  // namespace freeflight::config

// The case file as plain structs. Each struct lists its keys once, in `fields(v)`:
//   v(key, member, unit, rule, meaning)
// and that single list drives the strict reader, the resolved-case writer and docs/case-reference.md.
// Defaults are the member initialisers. Units are SI for flier and rigid-body cases; flow-validation
// cases are written non-dimensionally (unit reference length, velocity and density, nu = 1/Re).
// Grid lengths are in reference lengths (the mean chord c_m for a flier).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "freeflight/config/schema.hpp"

namespace freeflight::config {

using Vec3 = std::array<double, 3>;
using Mat3 = std::array<std::array<double, 3>, 3>;

/// `case`: what is simulated.
struct CaseSection {
  std::string name = "case";
  std::string type;
  std::string description;

  template <class V>
  void fields(V& v) {
    v("name", name, "", Rule::name(), "Name of the run; the default output folder is output/NAME.");
    v("type", type, "", Rule::one_of({"flier", "rigid_body", "flow", "solid"}).must(),
      "What is simulated: `flier` (body + wings in a fluid, the paper's cases), `rigid_body` (the "
      "6-DOF body alone, no fluid), `flow` (a flow-solver validation case on given blocks), `solid` (a rigid "
      "solid moving freely in the fluid under gravity, e.g. a settling sphere).");
    v("description", description, "", Rule::any(), "Free text, copied into outputs.");
  }
};

/// `fluid`: the medium.
struct FluidConfig {
  double density = 1.225;
  double kinematic_viscosity = 1.5e-5;
  std::optional<double> reynolds;

  template <class V>
  void fields(V& v) {
    v("density", density, "kg/m^3", Rule::positive(), "Fluid density rho (flier and solid cases).");
    v("kinematic_viscosity", kinematic_viscosity, "m^2/s", Rule::positive(),
      "Kinematic viscosity nu (flier and solid cases).");
    v("reynolds", reynolds, "", Rule::positive(),
      "Reynolds number of a non-dimensional `flow` case (required there). Flier cases derive Re = "
      "c_m u_ref / nu and must leave this unset.");
  }
};

/// `time`: physical time stepping and the run length.
struct TimeConfig {
  std::string mode = "unsteady";
  std::optional<double> dt;
  std::optional<std::int64_t> steps_per_cycle;
  double start = 0.0;
  std::optional<double> end;
  std::optional<std::int64_t> steps;

  template <class V>
  void fields(V& v) {
    v("mode", mode, "", Rule::one_of({"unsteady", "steady"}),
      "`unsteady`: dual time stepping in physical time; `steady`: pseudo-time iterations only (flow cases).");
    v("dt", dt, "s", Rule::positive(),
      "Physical time step (non-dimensional in flow cases). Flier cases give either this or steps_per_cycle.");
    v("steps_per_cycle", steps_per_cycle, "", Rule::range(1, 1e7),
      "Flier cases: time steps per wingbeat cycle, dt = 1 / (f * steps_per_cycle).");
    v("start", start, "s", Rule::nonnegative(), "Physical time at the first step.");
    v("end", end, "s", Rule::positive(),
      "Physical time at which the run ends (rigid_body and flow cases; fliers end with their last phase).");
    v("steps", steps, "", Rule::range(1, 1e9),
      "Run length in time steps; when given it overrides `end` and the phases' length. Counted from `start`, "
      "also after --restart: the step the run ends at, not the number of steps after the snapshot.");
  }
};

/// `flow`: the pseudo-compressibility solver's numerical parameters.
struct FlowConfig {
  double beta = 10.0;
  double cfl_tau = 50.0;
  std::int64_t max_subiterations = 50;
  double residual_drop = 1.0e-3;
  double divergence_tolerance = 1.0e-4;
  double muscl_kappa = 1.0 / 3.0;
  double upwind_dissipation = 1.0;
  std::string limiter = "none";
  std::string wall_pressure = "extrapolate";
  std::string viscous_volume = "face";
  bool mass_correction = true;
  std::string mass_correction_rule = "residual";
  double lusgs_relaxation = 1.0;
  std::int64_t wall_block_subiterations = 1;
  bool wall_normal_lines = false;
  std::int64_t tile_points = 100000;
  std::int64_t far_tiles_every = 1;
  std::int64_t anderson_depth = 0;
  std::string subiterations = "lusgs";
  std::int64_t krylov_vectors = 20;
  double krylov_tolerance = 0.05;
  std::int64_t steady_max_iterations = 20000;
  double steady_tolerance = 1.0e-8;
  std::string initial_condition = "uniform";
  Vec3 initial_velocity{0.0, 0.0, 0.0};
  double initial_pressure = 0.0;

  template <class V>
  void fields(V& v) {
    v("beta", beta, "", Rule::positive(),
      "Artificial-compressibility parameter beta (non-dimensional, with u_ref^2).");
    v("cfl_tau", cfl_tau, "", Rule::positive(), "CFL number of the local pseudo-time step.");
    v("max_subiterations", max_subiterations, "", Rule::at_least(1),
      "Most pseudo-time sub-iterations per physical step.");
    v("residual_drop", residual_drop, "", Rule::open(0.0, 1.0),
      "Sub-iterations stop when the residual L2 norm has fallen by this factor from its largest value in the step ...");
    v("divergence_tolerance", divergence_tolerance, "", Rule::positive(),
      "... and max |div u| (non-dimensional) is below this.");
    v("muscl_kappa", muscl_kappa, "", Rule::range(-1.0, 1.0),
      "MUSCL parameter kappa of the convective reconstruction (1/3: third-order upwind-biased).");
    v("upwind_dissipation", upwind_dissipation, "", Rule::range(0.05, 1.0),
      "Factor on the upwind part of Roe's flux, |A| (q_R - q_L) / 2 between the MUSCL states (1: Roe's flux). "
      "Below 1 the scheme keeps its third-order central part and less of its fourth-order dissipation, which "
      "in a coarse wake acts as a lower Reynolds number (docs/overset.md, \"The wake at Re = 300\"); too little "
      "lets grid-scale wiggles grow.");
    v("limiter", limiter, "", Rule::one_of({"none", "minmod", "van_albada"}), "Slope limiter of MUSCL.");
    v("wall_pressure", wall_pressure, "", Rule::one_of({"extrapolate", "acceleration", "zero_gradient"}),
      "Wall pressure: `extrapolate` = linear extrapolation from the interior along the grid line leaving the "
      "wall (d2p/ds2 = 0; the gradient then follows the interior momentum balance, viscous and acceleration "
      "terms included), `acceleration` = dp/dn = -a_wall . n (the paper), `zero_gradient` = dp/dn = 0. "
      "docs/method.md: extrapolate makes steady results independent of beta.");
    v("viscous_volume", viscous_volume, "", Rule::one_of({"face", "point_mean"}),
      "The volume in the viscous coefficients nu S_d.S_e / V of a face between two points: `face` = S_d . (x_1 - "
      "x_0), the face's own cell (exact for a parallelepiped); `point_mean` = the mean of the two points' volumes "
      "(before 25 Dec 2026). On the wing grid's wall-normal stretching (a ratio of 1.46) `point_mean` made the "
      "wall shear of Stokes' first problem 25% too large, `face` 5% (docs/results.md, \"Stokes' first problem on "
      "the wing\"); on a uniform grid the two are the same.");
    v("mass_correction", mass_correction, "", Rule::any(),
      "Overset blocks with no far-field or outlet face (an O-grid round a wall) shed the mass excess that "
      "the interpolated receivers bring by a uniform normal velocity taken off the receivers of their overset "
      "faces, so that their continuity residuals can sum to zero: without it their sub-iterations stall and "
      "the converged forces depend on beta. docs/method.md, \"The fly's step\".");
    v("mass_correction_rule", mass_correction_rule, "", Rule::one_of({"residual", "receiver_flux"}),
      "How the mass correction's uniform normal velocity is found: `residual` = accumulated from the block's net "
      "continuity residual every sub-iteration (fastest convergence; the converged state depends on the path by "
      "~0.2% of |F| on the fly, a few % of a small force component from rest); `receiver_flux` = at every "
      "exchange, the value that makes the interpolated receivers' volume flux through the inner receiver plane "
      "zero (one converged state, symmetric for a symmetric flier; converges about 3x slower at 40 "
      "sub-iterations). docs/method.md, \"The fly's step\".");
    v("lusgs_relaxation", lusgs_relaxation, "", Rule::range(0.5, 2.0),
      "The factor omega on the spectral radii of the LU-SGS sweeps (A+- = (A +- omega rho I)/2 and the diagonal): "
      "1 is the classical, diagonally dominant scheme; below 1 the sweeps converge faster but may lose stability "
      "(the fly: 0.7 halves the residual after 50 sub-iterations, 0.5 diverged). Results at convergence do not "
      "depend on it on one block; overset blocks' by a little (see wall_block_subiterations).");
    v("wall_block_subiterations", wall_block_subiterations, "", Rule::range(1, 20),
      "Overset grids, `lusgs`: how many LU-SGS sub-iterations each body-fitted block (one with a wall face) takes "
      "per sub-iteration of the whole system, the extra ones with its receivers held. Its near-wall layers converge "
      "slowest, and it holds few points: the fly's 3 cost 30% more per sub-iteration and halve the force error at "
      "30 (docs/method.md, \"The fly's step\"). Converged results move by about 0.2% of |F| with it (the mass "
      "correction's uniform velocity is set by the iteration's path).");
    v("wall_normal_lines", wall_normal_lines, "", Rule::any(),
      "LU-SGS: in a block (or tile) with a wall face, each sweep solves the grid lines normal to that wall "
      "implicitly (a 4x4 block-tridiagonal solve of the sweeps' own split Jacobians along the line) instead of "
      "point by point; the other two directions are swept as before. Aimed at the thin first cells off a wall, "
      "where the point sweeps converge slowest. Changes the rate, not the converged answer (docs/method.md, "
      "\"The fly's step\").");
    v("tile_points", tile_points, "points", Rule::range(1000, 1000000000),
      "Overset grids: every block is solved in tiles of at most this many points (cut along its directions that "
      "are neither periodic nor normal to a solid's wall; neighbouring tiles exchange their ghost layers once per "
      "sub-iteration). The "
      "tiles, not the ranks, are the units of the solve: the same case gives the same answer on any number of "
      "ranks, and more tiles let more ranks share a large background (docs/parallel.md).");
    v("far_tiles_every", far_tiles_every, "", Rule::range(1, 100),
      "Overset grids, `lusgs`: a tile of a block without a wall (a background) that holds no receiver and gives "
      "values to none (away from the other blocks, as the connectivity finds it at every step) takes its "
      "sub-iteration only every this-many sub-iterations of a step (its first one included, staggered over the "
      "tiles), its residual norms the last it computed; the other tiles take every one. 1: every tile every "
      "sub-iteration. The fly's background in 27 tiles with 8: 35% less time per step on one rank, its wall forces as close "
      "to a converged reference as with every tile every sub-iteration (docs/method.md, \"Far tiles\"). Steady solves "
      "take more iterations with it (the coarse sphere 1023 against 828), each cheaper.");
    v("anderson_depth", anderson_depth, "", Rule::range(0, 30),
      "Overset grids, `lusgs`, unsteady steps: Anderson acceleration of the sub-iterations. One sub-iteration of "
      "the whole system (every tile's sweeps and the enclosed blocks' mass correction) is taken as a fixed-point "
      "map, and its next iterate is mixed from the last this-many: a least-squares combination that for a linear "
      "map is GMRES. It reaches the global modes that the tiles' exchange passes on slowly (the fly's pressure "
      "level round the wings). Costs 2 x depth x 4 doubles per mixed point (the far tiles are left out) and a few "
      "vector operations per sub-iteration; 0: off. The shipped fly (15, with far_tiles_every 2 and 4 wall-block "
      "sweeps) reaches both tolerances in a median of 29.5 sub-iterations where 45 left max |div u| at 5e-3, its "
      "forces within 0.3-0.4% of a 100x tighter run (docs/method.md, \"Anderson acceleration\").");
    v("subiterations", subiterations, "", Rule::one_of({"lusgs", "newton_krylov"}),
      "How an unsteady step's sub-iterations solve its equations: `lusgs` = one LU-SGS sweep pair in local "
      "pseudo-time per sub-iteration; `newton_krylov` = Newton steps whose linear systems GMRES solves "
      "(Jacobian-free, the LU-SGS sweeps as preconditioner; every residual evaluation counts as a "
      "sub-iteration). Steady mode always uses lusgs. docs/method.md, \"The fly's step\".");
    v("krylov_vectors", krylov_vectors, "", Rule::range(1, 200),
      "newton_krylov: GMRES vectors per Newton step (the restart length; memory: 4 doubles per point each).");
    v("krylov_tolerance", krylov_tolerance, "", Rule::open(0.0, 1.0),
      "newton_krylov: each Newton step's GMRES stops when the linear residual has fallen by this factor.");
    v("steady_max_iterations", steady_max_iterations, "", Rule::at_least(1),
      "Steady mode: most pseudo-time iterations.");
    v("steady_tolerance", steady_tolerance, "", Rule::positive(),
      "Steady mode: stop when the residual L2 norm, relative to its largest value, is below this (every block).");
    v("initial_condition", initial_condition, "", Rule::one_of({"uniform", "taylor_green"}),
      "`uniform`: initial_velocity and initial_pressure everywhere; `taylor_green`: the 2-D Taylor-Green vortex "
      "u = sin x cos y, v = -cos x sin y, p = (cos 2x + cos 2y)/4 (the periodic box [0, 2 pi]^2).");
    v("initial_velocity", initial_velocity, "u_ref", Rule::any(), "Initial velocity everywhere (global axes).");
    v("initial_pressure", initial_pressure, "rho u_ref^2", Rule::any(), "Initial pressure everywhere.");
  }
};

/// One face of a block: its boundary condition.
struct BoundaryConfig {
  std::string type = "farfield";
  Vec3 velocity{0.0, 0.0, 0.0};
  double pressure = 0.0;
  double angular_frequency = 0.0;

  template <class V>
  void fields(V& v) {
    v("type", type, "", Rule::one_of({"wall", "farfield", "inlet", "outlet", "slip", "symmetry", "periodic", "overset", "axis"}),
      "Boundary condition of the face (`axis`: the closed end of an O-grid, where the grid lines meet "
      "half a cell beyond the face).");
    v("velocity", velocity, "u_ref", Rule::any(),
      "Wall: velocity of the wall besides the block's own motion; inlet: inflow velocity.");
    v("pressure", pressure, "rho u_ref^2", Rule::any(), "Outlet / far-field pressure.");
    v("angular_frequency", angular_frequency, "1/t_ref", Rule::nonnegative(),
      "When > 0 the face velocity oscillates as velocity * cos(angular_frequency * t) (Stokes' plate).");
  }
};

/// The six faces of a block.
struct BoundarySet {
  BoundaryConfig imin, imax, jmin, jmax, kmin, kmax;

  template <class V>
  void fields(V& v) {
    v("imin", imin, "", Rule::any(), "Face i = 1.");
    v("imax", imax, "", Rule::any(), "Face i = ni.");
    v("jmin", jmin, "", Rule::any(), "Face j = 1.");
    v("jmax", jmax, "", Rule::any(), "Face j = nj.");
    v("kmin", kmin, "", Rule::any(), "Face k = 1.");
    v("kmax", kmax, "", Rule::any(), "Face k = nk.");
  }
};

/// Cartesian (background) block generator: uniform core, geometric stretching outside it.
struct CartesianGenerator {
  Vec3 extent_min{-1.0, -1.0, -1.0};
  Vec3 extent_max{1.0, 1.0, 1.0};
  std::optional<Vec3> uniform_min;
  std::optional<Vec3> uniform_max;
  double max_stretch_ratio = 1.2;
  Vec3 wall_clustering{0.0, 0.0, 0.0};

  template <class V>
  void fields(V& v) {
    v("extent_min", extent_min, "L_ref", Rule::any(), "Lower corner of the block.");
    v("extent_max", extent_max, "L_ref", Rule::any(), "Upper corner of the block.");
    v("uniform_min", uniform_min, "L_ref", Rule::any(),
      "Lower corner of the uniformly spaced core (unset: the whole block is uniform).");
    v("uniform_max", uniform_max, "L_ref", Rule::any(), "Upper corner of the uniformly spaced core.");
    v("max_stretch_ratio", max_stretch_ratio, "", Rule::range(1.0, 2.0),
      "Largest ratio of neighbouring spacings outside the core.");
    v("wall_clustering", wall_clustering, "", Rule::range(0.0, 10.0),
      "Per axis: > 0 clusters the points towards both ends, x = (1 + tanh(c (s - 1/2)) / tanh(c/2)) / 2 of the "
      "extent (e.g. a cavity's walls); 0: uniform or the uniform core above. Not with uniform_min/max.");
  }
};

/// Sphere O-grid generator (validation case).
struct SphereGenerator {
  double radius = 0.5;
  double outer_radius = 10.0;
  double wall_spacing = 0.01;
  std::array<double, 2> wake_clustering{0.0, 0.0};

  template <class V>
  void fields(V& v) {
    v("radius", radius, "L_ref", Rule::positive(), "Sphere radius.");
    v("outer_radius", outer_radius, "L_ref", Rule::positive(), "Radius of the block's outer face.");
    v("wall_spacing", wall_spacing, "L_ref", Rule::positive(), "First wall-normal spacing.");
    v("wake_clustering", wake_clustering, "", Rule::range(0.0, 0.9),
      "[around, along]: the angles concentrated towards the x axis on the equator, the front and the wake of a flow "
      "along x (the poles are at +-z): the azimuth's spacing there (1 - around)/(1 + around) of that at +-y, the "
      "polar angle's (1 - along)/(1 + along) of the poles'; [0, 0]: uniform angles.");
  }
};

/// Body-fitted block around the flier's body.
struct BodyGenerator {
  std::string shape = "maeda";
  double outer_distance = 1.0;
  double wall_spacing = 0.01;

  template <class V>
  void fields(V& v) {
    v("shape", shape, "", Rule::one_of({"maeda", "ellipsoid"}),
      "Body surface: Maeda's fruit-fly body (reference/drosophila.yaml) or an ellipsoid of the same length and girth.");
    v("outer_distance", outer_distance, "L_ref", Rule::positive().at_most(1000.0), "Distance of the outer face from the surface.");
    v("wall_spacing", wall_spacing, "L_ref", Rule::positive(), "First wall-normal spacing.");
  }
};

/// Body-fitted block around one wing.
struct WingGenerator {
  std::string side = "right";
  double thickness = 0.02;
  double outer_distance = 1.0;
  double wall_spacing = 0.005;
  std::optional<double> length;

  template <class V>
  void fields(V& v) {
    v("side", side, "", Rule::one_of({"right", "left"}), "Which wing.");
    v("thickness", thickness, "L_w", Rule::positive().at_most(1.0), "Wing thickness, in wing lengths (rounded edges).");
    v("outer_distance", outer_distance, "L_ref", Rule::positive().at_most(1000.0), "Distance of the outer face from the surface.");
    v("wall_spacing", wall_spacing, "L_ref", Rule::positive(), "First wall-normal spacing.");
    v("length", length, "L_ref", Rule::positive().at_most(1000.0),
      "Flow cases only (a wing held fixed in a stream, e.g. cases/validation/stokes_wing.yaml): the wing length R, "
      "root to tip, in reference lengths; the wing lies in its own frame (x chordwise, leading edge +, y root to "
      "tip, z normal), the hinge at the origin. Flier cases take R from flier.wing_length / flier.mean_chord.");
  }
};

/// A block read from a multi-block Plot3D file.
struct Plot3dGenerator {
  std::string file;
  std::string format = "binary";
  std::int64_t block = 0;

  template <class V>
  void fields(V& v) {
    v("file", file, "", Rule::any().must(), "Path of the Plot3D grid file (relative to the case file).");
    v("format", format, "", Rule::one_of({"binary", "ascii"}), "Plot3D flavour: whole, multi-block.");
    v("block", block, "", Rule::nonnegative(), "Index of the block in the file (0-based).");
  }
};

/// One structured block of the grid system.
/// A prescribed rigid motion of a block in a `flow` case: translation velocity and angular velocity
/// about `center`, constant or oscillating as cos(angular_frequency t).
struct BlockMotion {
  Vec3 velocity{0.0, 0.0, 0.0};
  Vec3 angular_velocity{0.0, 0.0, 0.0};
  Vec3 center{0.0, 0.0, 0.0};
  double angular_frequency = 0.0;

  template <class V>
  void fields(V& v) {
    v("velocity", velocity, "u_ref", Rule::any(), "Translation velocity V (global axes).");
    v("angular_velocity", angular_velocity, "1/t_ref", Rule::any(),
      "Angular velocity Omega (global axes; radians per t_ref) about `center`.");
    v("center", center, "L_ref", Rule::any(), "The point the block turns about, at t = 0.");
    v("angular_frequency", angular_frequency, "1/t_ref", Rule::nonnegative(),
      "0: constant V and Omega from t = 0; > 0: V cos(omega t) and Omega cos(omega t) (the block oscillates "
      "about its t = 0 position, e.g. Stokes' plate as a moving grid).");
  }
};

struct BlockConfig {
  std::string name;
  std::string generator;
  std::optional<std::array<std::int64_t, 3>> dims;
  std::string attached_to = "none";
  std::optional<CartesianGenerator> cartesian;
  std::optional<SphereGenerator> sphere;
  std::optional<BodyGenerator> body;
  std::optional<WingGenerator> wing;
  std::optional<Plot3dGenerator> plot3d;
  BoundarySet boundaries;
  std::optional<BlockMotion> motion;

  template <class V>
  void fields(V& v) {
    v("name", name, "", Rule::name().must(), "Block name (unique).");
    v("generator", generator, "", Rule::one_of({"cartesian", "sphere", "body", "wing", "plot3d"}).must(),
      "How the block is made; the section of the same name holds its parameters.");
    v("dims", dims, "", Rule::range(2, 100000).sizes(3, 3),
      "Points in i, j, k (required except for plot3d, where the file gives them); at most 100000 each; a body-fitted block (sphere, body, wing) needs at least 3 in k.");
    v("attached_to", attached_to, "", Rule::one_of({"none", "body", "right_wing", "left_wing"}),
      "Rigid frame the block moves with (`none`: fixed in the global frame).");
    v("cartesian", cartesian, "", Rule::any(), "Parameters of the `cartesian` generator.");
    v("sphere", sphere, "", Rule::any(), "Parameters of the `sphere` generator.");
    v("body", body, "", Rule::any(), "Parameters of the `body` generator.");
    v("wing", wing, "", Rule::any(), "Parameters of the `wing` generator.");
    v("plot3d", plot3d, "", Rule::any(), "Parameters of the `plot3d` generator.");
    v("boundaries", boundaries, "", Rule::any(), "Boundary condition of each face.");
    v("motion", motion, "", Rule::any(),
      "`flow` cases: a prescribed rigid motion of the block (unset: fixed). Walls move with it; probes and lines "
      "are located at the start and then follow the block.");
  }
};

/// `grid`: the blocks.
struct GridConfig {
  std::int64_t ghost_layers = 2;
  std::vector<BlockConfig> blocks;
  bool remesh = true;

  template <class V>
  void fields(V& v) {
    v("ghost_layers", ghost_layers, "", Rule::range(2, 4),
      "Ghost (and overset fringe) layers around every block; the third-order stencil needs 2.");
    v("blocks", blocks, "", Rule::any().sizes(1, 64).must(), "The structured blocks, background first.");
    v("remesh", remesh, "", Rule::any(),
      "Fliers in the fluid, free phases: the background (the first block, `cartesian`) moves by whole cells of its "
      "uniform core whenever the CM has moved a cell away from its place in it, its flow moved with it, so that the "
      "flier's blocks stay in the uniform region (the paper's remeshing; docs/overset.md). false: it stays.");
  }
};

/// `flier`: the insect's mass properties and wing geometry (SI).
struct FlierConfig {
  std::optional<double> mean_chord;
  std::optional<double> wing_length;
  double mass = 0.0;
  Vec3 inertia{0.0, 0.0, 0.0};
  std::optional<Mat3> inertia_tensor;
  double gravity = 9.80665;
  std::optional<double> body_mass;
  std::optional<double> wing_mass;
  bool body_oscillation = true;
  std::string tethered_body = "fixed";
  Vec3 hinge{0.0, 0.0, 0.0};
  Vec3 body_cm{0.0, 0.0, 0.0};

  template <class V>
  void fields(V& v) {
    v("mean_chord", mean_chord, "m", Rule::positive(), "Mean chord c_m: the reference length (required for fliers).");
    v("wing_length", wing_length, "m", Rule::positive(),
      "Wing length R, root to tip, in u_ref = 2 Phi R f (required for fliers).");
    v("mass", mass, "kg", Rule::positive().must(), "Total mass M of the flier (body + wings).");
    v("inertia", inertia, "kg m^2", Rule::positive().must(),
      "Cycle-averaged principal moments of inertia about the CM: [J_x', J_y', J_z'] (roll, pitch, yaw).");
    v("inertia_tensor", inertia_tensor, "kg m^2", Rule::any(),
      "Full symmetric inertia tensor in body axes (replaces `inertia`; must be positive definite).");
    v("gravity", gravity, "m/s^2", Rule::nonnegative(), "Gravitational acceleration, along -z global.");
    v("body_mass", body_mass, "kg", Rule::positive(),
      "Body mass m_b for the body oscillation (unset with wing_mass unset: from uniform density over the body "
      "and wing solids of the grid).");
    v("wing_mass", wing_mass, "kg", Rule::positive(),
      "Mass m_w of one wing for the body oscillation (unset with body_mass given: (M - m_b) / 2; given alone: "
      "m_b = M - 2 m_w; given with body_mass: m_b + 2 m_w = M).");
    v("body_oscillation", body_oscillation, "", Rule::any(),
      "Simplified body oscillation (paper eqs. 18-20): the body is offset from the flier CM by "
      "-(2 m_w / M) times the x'z' part of a wing CM's position relative to the body, so the CM stays put.");
    v("tethered_body", tethered_body, "", Rule::one_of({"fixed", "oscillating"}),
      "The body in the tethered phases before the first free phase. `fixed` (the paper: \"the body of the insect "
      "was fixed in space until the end of the fifth wingbeat cycle\"): it holds the place the oscillation gives "
      "it at the release (the start of the first free phase), so the oscillation starts there without a jump in "
      "position; with no free phase, the place it would have at the end of the last phase (where a free case "
      "restarted from that run's last snapshot releases it). `oscillating`: the oscillation runs from t = 0.");
    v("hinge", hinge, "m", Rule::any(),
      "Right-wing hinge relative to the body's reference point (the point the body's shape is drawn about), body "
      "axes x' forward, y' left, z' up: the right wing has y' < 0; the left hinge mirrors it about the x'z' plane.");
    v("body_cm", body_cm, "m", Rule::any(),
      "The body's own CM relative to its reference point, body axes (y' = 0 by symmetry). The flier's CM, which "
      "the dynamics moves and the torque is taken about, is the mass-weighted mean of it and the wings' CMs: the "
      "body's reference point sits at -(1 - 2 m_w / M) body_cm - (2 m_w / M) P(wing CM) from it. [0, 0, 0]: the "
      "reference point is the body's CM. The shipped fly: the volume centroid of its body grid (uniform density, "
      "the paper; scripts/flier_inertia.py).");
  }
};

/// `solid`: a rigid solid of uniform density moving freely in the fluid (SI). Its blocks are built
/// about the grid origin (the solid's centre, in its own axes) and placed at dynamics.initial.
struct SolidConfig {
  std::string shape = "sphere";
  double diameter = 0.0;
  double density = 0.0;
  double gravity = 9.80665;
  std::optional<double> reference_speed;
  double virtual_added_mass = 0.5;
  std::int64_t coupling_iterations = 1;
  double coupling_tolerance = 1.0e-3;

  template <class V>
  void fields(V& v) {
    v("shape", shape, "", Rule::one_of({"sphere"}), "The solid's shape (its mass and inertia follow from it).");
    v("diameter", diameter, "m", Rule::positive().must(), "Diameter D: the reference length L_ref.");
    v("density", density, "kg/m^3", Rule::positive().must(), "The solid's density rho_s (uniform).");
    v("gravity", gravity, "m/s^2", Rule::nonnegative(),
      "Gravitational acceleration, along -z global; the solid also feels the buoyancy rho V g along +z (the "
      "flow's pressure holds no hydrostatic part).");
    v("reference_speed", reference_speed, "m/s", Rule::positive(),
      "Reference speed u_ref of the flow's units (Re = u_ref D / nu). Unset: the gravitational speed "
      "sqrt(|rho_s / rho - 1| g D).");
    v("virtual_added_mass", virtual_added_mass, "rho V", Rule::range(0.0, 10.0),
      "Stabilises the explicit coupling of a light solid: a mass C rho V is added to both sides of the rigid body's "
      "equation, with the acceleration of the previous step on the fluid's side (exact when the acceleration is "
      "steady; 0: the flier's plain explicit coupling, unstable for density ratios near 1; docs/overset.md, \"A free "
      "solid\").");
    v("coupling_iterations", coupling_iterations, "", Rule::range(1, 50),
      "1: explicit coupling (each step's body motion driven by the wrench of the step before). Above 1: sub-iterated "
      "(implicit) coupling: the step is taken again, the body advanced with a new guess of the wrench at the step's "
      "end (Aitken-relaxed), until the fluid's wrench agrees with the guess to coupling_tolerance or this many "
      "flow steps were taken; each costs a flow step and a connectivity.");
    v("coupling_tolerance", coupling_tolerance, "", Rule::open(0.0, 1.0),
      "Sub-iterated coupling: the largest change of the force (and of the torque over D) between two guesses, "
      "relative to the solid's weight less its buoyancy, at which a step is converged.");
  }
};

/// One Fourier series of a wing angle, in radians, in the wingbeat phase t/T:
/// angle = a0 + sum_n (a_n cos 2 pi n t/T + b_n sin 2 pi n t/T).
struct FourierSeries {
  std::vector<double> a;
  std::vector<double> b;

  template <class V>
  void fields(V& v) {
    v("a", a, "rad", Rule::range(-10.0, 10.0).sizes(1, 64).must(), "Cosine coefficients a_0 .. a_N.");
    v("b", b, "rad", Rule::range(-10.0, 10.0).sizes(1, 64).must(), "Sine coefficients b_0 .. b_N (b_0 must be 0).");
  }
};

/// Base wing-angle waveforms as Fourier series (default: Maeda's fruit-fly hover set).
struct FourierKinematics {
  FourierSeries positional{{0.22700, 1.24020, 0.03610, -0.00360}, {0.0, 0.08880, -0.07000, 0.01250}};
  FourierSeries elevation{{0.16125, 0.06750, 0.14500, 0.00540}, {0.0, 0.03670, 0.06840, -0.03390}};
  FourierSeries feathering{{-0.00864, -0.04890, -0.02056, 0.19649}, {0.0, -1.17586, -0.01216, -0.17590}};

  template <class V>
  void fields(V& v) {
    v("positional", positional, "rad", Rule::any(), "Positional (sweep) angle in the stroke plane.");
    v("elevation", elevation, "rad", Rule::any(), "Elevation angle out of the stroke plane.");
    v("feathering", feathering, "rad", Rule::any(), "Feathering angle about the wing's span axis.");
  }
};

/// Berman & Wang (2007) parametric waveforms (defaults: the least-squares fit to Maeda's set).
struct BermanWangKinematics {
  double phi_m = 71.2, phi_k = 0.01, phi_0 = 13.0, phi_phase = 85.9;
  double theta_m = 9.2;
  std::int64_t theta_n = 2;
  double theta_phase = -25.3, theta_0 = 9.2;
  double eta_m = 58.9, eta_c = 1.79, eta_phase = -1.6, eta_0 = -0.5;

  template <class V>
  void fields(V& v) {
    v("phi_m", phi_m, "deg", Rule::nonnegative(), "Positional half-amplitude.");
    v("phi_k", phi_k, "", Rule::range(1e-6, 0.999999), "Positional shape K (0: sinusoid, 1: triangle).");
    v("phi_0", phi_0, "deg", Rule::any(), "Positional mean.");
    v("phi_phase", phi_phase, "deg", Rule::any(), "Positional phase.");
    v("theta_m", theta_m, "deg", Rule::nonnegative(), "Elevation amplitude.");
    v("theta_n", theta_n, "", Rule::range(1, 2), "Elevation harmonic N (1: oval, 2: figure-8).");
    v("theta_phase", theta_phase, "deg", Rule::any(), "Elevation phase.");
    v("theta_0", theta_0, "deg", Rule::any(), "Elevation mean.");
    v("eta_m", eta_m, "deg", Rule::nonnegative(), "Feathering amplitude.");
    v("eta_c", eta_c, "", Rule::positive().at_most(1000.0), "Feathering shape C_eta (0: sinusoid, large: square wave).");
    v("eta_phase", eta_phase, "deg", Rule::any(), "Feathering phase.");
    v("eta_0", eta_0, "deg", Rule::any(), "Feathering mean.");
  }
};

/// One row of the per-cycle kinematic schedule (the paper's Table 3), angles in degrees.
struct ScheduleEntry {
  std::array<std::int64_t, 2> cycles{1, 1};
  double amplitude = 0.0;
  double mean_positional = 0.0;
  double aspa = 0.0;

  template <class V>
  void fields(V& v) {
    v("cycles", cycles, "", Rule::at_least(1).must(), "First and last wingbeat cycle of this row, 1-based, inclusive.");
    v("amplitude", amplitude, "deg", Rule::open(0.0, 360.0).must(), "Wingbeat amplitude Phi (peak to peak).");
    v("mean_positional", mean_positional, "deg", Rule::range(-180.0, 180.0).must(), "Mean positional angle.");
    v("aspa", aspa, "deg", Rule::range(-180.0, 180.0).must(),
      "Anatomical stroke plane angle: the stroke plane's angle relative to the body.");
  }
};

/// `kinematics`: wing motion.
/// `kinematics.trim`: `freeflight trim` (docs/trim.md).
struct TrimConfig {
  double tolerance = 1.0e-3;
  std::int64_t max_iterations = 10;
  Vec3 steps_deg{1.0, 1.0, 2.0};
  double cfd_tolerance = 0.02;
  std::int64_t cfd_max_iterations = 6;
  std::int64_t cfd_first_cycles = 3;
  std::int64_t cfd_cycles = 2;
  double max_amplitude_deg = 180.0;

  template <class V>
  void fields(V& v) {
    v("tolerance", tolerance, "", Rule::range(1e-8, 0.5),
      "Trim is reached when |F_x|/W, |F_z - W|/W and |M_y|/(W c_m) are all below this (cycle means; the "
      "quasi-steady model).");
    v("max_iterations", max_iterations, "", Rule::range(1, 100), "Most Newton-Broyden steps (the quasi-steady model).");
    v("steps_deg", steps_deg, "deg", Rule::range(1e-3, 20.0),
      "Central-difference steps of the Jacobian in amplitude, mean positional angle and ASPA.");
    v("cfd_tolerance", cfd_tolerance, "", Rule::range(1e-4, 0.5),
      "The CFD trim (dynamics.aerodynamics cfd) is reached when the three cycle-mean residuals of an evaluation's "
      "last cycle are all below this.");
    v("cfd_max_iterations", cfd_max_iterations, "", Rule::range(0, 100),
      "Most Broyden steps of the CFD trim (CFD evaluations after the first).");
    v("cfd_first_cycles", cfd_first_cycles, "", Rule::range(1, 20),
      "The CFD trim's first evaluation: cycles from rest (or from --restart) at the quasi-steady trim; its last "
      "cycle's means are its residual.");
    v("cfd_cycles", cfd_cycles, "", Rule::range(1, 20),
      "Each later CFD evaluation: cycles continued from the one before with the new parameters (blended in over "
      "kinematics.blend_cycles); its last cycle's means are its residual.");
    v("max_amplitude_deg", max_amplitude_deg, "deg", Rule::range(10.0, 360.0),
      "The CFD trim stops (exit 3) when a step asks for a larger amplitude than this, and says what it asked for.");
  }
};

struct KinematicsConfig {
  double frequency = 0.0;
  std::string waveform = "fourier";
  FourierKinematics fourier;
  std::optional<BermanWangKinematics> berman_wang;
  double phase_shift_cycles = 0.0;
  double blend_cycles = 0.2;
  std::vector<ScheduleEntry> schedule;
  TrimConfig trim;

  template <class V>
  void fields(V& v) {
    v("frequency", frequency, "Hz", Rule::range(1e-3, 1e5).must(), "Wingbeat frequency f.");
    v("waveform", waveform, "", Rule::one_of({"fourier", "berman_wang"}), "Base waveform family.");
    v("fourier", fourier, "", Rule::any(), "Base waveforms of the `fourier` family.");
    v("berman_wang", berman_wang, "", Rule::any(), "Parameters of the `berman_wang` family.");
    v("phase_shift_cycles", phase_shift_cycles, "T", Rule::half_open(0.0, 1.0),
      "The base waveform is evaluated at phase t/T + this, so that each cycle starts at the end of the upstroke. "
      "The paper shifts its base data by 0.1; Maeda's Fourier set (the default) already starts there, so 0.");
    v("blend_cycles", blend_cycles, "T", Rule::range(0.01, 1.0),
      "Duration of the tanh transition to a schedule row's parameters, at the start of its first cycle "
      "(motion before that cycle is unchanged; docs/frames.md).");
    v("schedule", schedule, "", Rule::any().sizes(1, 100000).must(),
      "Per-cycle amplitude, mean positional angle and ASPA; rows cover cycles 1.. without gaps.");
    v("trim", trim, "", Rule::any(), "Parameters of `freeflight trim` (docs/trim.md).");
  }
};

/// `dynamics.initial`: the rigid body's state at the start (global frame unless stated).
struct InitialState {
  Vec3 position{0.0, 0.0, 0.0};
  Vec3 velocity{0.0, 0.0, 0.0};
  double yaw_deg = 0.0, pitch_deg = 0.0, roll_deg = 0.0;
  Vec3 angular_velocity{0.0, 0.0, 0.0};

  template <class V>
  void fields(V& v) {
    v("position", position, "m", Rule::any(), "Centre of mass.");
    v("velocity", velocity, "m/s", Rule::any(), "Velocity of the centre of mass.");
    v("yaw_deg", yaw_deg, "deg", Rule::range(-360.0, 360.0), "Yaw (Z-Y-X order: yaw, then pitch, then roll).");
    v("pitch_deg", pitch_deg, "deg", Rule::range(-90.0, 90.0), "Pitch, nose-up positive.");
    v("roll_deg", roll_deg, "deg", Rule::range(-360.0, 360.0), "Roll.");
    v("angular_velocity", angular_velocity, "rad/s", Rule::any(), "Angular velocity in body axes.");
  }
};

/// `dynamics.quasi_steady`: the blade-element model of aerodynamics: quasi_steady (docs/quasi_steady.md).
struct QuasiSteadyConfig {
  std::int64_t strips = 40;
  double lift_factor = 1.0;
  double drag_factor = 1.0;
  bool rotational = true;
  bool added_mass = true;
  double downwash = 0.0;
  std::string inflow = "still";

  template <class V>
  void fields(V& v) {
    v("strips", strips, "", Rule::range(2, 10000), "Chordwise strips per wing, of equal width along the span.");
    v("lift_factor", lift_factor, "", Rule::range(0.0, 10.0),
      "Calibration factor on the translational lift coefficient (1: Dickinson et al. 1999 as measured).");
    v("drag_factor", drag_factor, "", Rule::range(0.0, 10.0), "Calibration factor on the translational drag coefficient.");
    v("rotational", rotational, "", Rule::any(), "Include the rotational force (Sane & Dickinson 2002).");
    v("added_mass", added_mass, "", Rule::any(), "Include the added-mass force of the wing's normal acceleration.");
    v("downwash", downwash, "m/s", Rule::range(-100.0, 100.0),
      "The air the wings move through descends at this uniform speed (global -z; 0: still air, the model as "
      "published): e.g. momentum theory's induced velocity of hover, sqrt(W / (2 rho A)) over the stroke disc A.");
    v("inflow", inflow, "", Rule::one_of({"still", "momentum"}),
      "The wake's induced flow: `still` none (besides `downwash`), `momentum` each strip's own descent of the air "
      "from the annular momentum balance of its cycle-mean lift over the first schedule row's cycle, the body held "
      "at dynamics.initial (blade-element momentum theory of hover, fixed for the run; docs/quasi_steady.md).");
  }
};

/// `dynamics.disturbance`: an extra wrench over a time window (a perturbation, e.g. a pitch impulse).
struct DisturbanceConfig {
  Vec3 force{0.0, 0.0, 0.0};
  Vec3 torque{0.0, 0.0, 0.0};
  double start = 0.0;
  double duration = 0.0;

  template <class V>
  void fields(V& v) {
    v("force", force, "N", Rule::any(), "Extra force, global axes.");
    v("torque", torque, "N m", Rule::any(), "Extra torque about the CM, body axes (a pitch impulse: [0, -I_y' a, 0] "
                                            "for a nose-up angular acceleration a; pitch is nose-up, y' points left).");
    v("start", start, "s", Rule::at_least(0.0), "When the disturbance begins.");
    v("duration", duration, "s", Rule::at_least(0.0), "How long it lasts (0: no disturbance).");
  }
};

/// `dynamics`: the 6-DOF rigid body.
struct DynamicsConfig {
  std::string aerodynamics = "cfd";
  Vec3 constant_force{0.0, 0.0, 0.0};
  Vec3 constant_torque{0.0, 0.0, 0.0};
  std::int64_t substeps = 10;
  std::string wrench_interpolation = "hold";
  std::vector<std::string> frozen;
  InitialState initial;
  QuasiSteadyConfig quasi_steady;
  DisturbanceConfig disturbance;

  template <class V>
  void fields(V& v) {
    v("aerodynamics", aerodynamics, "", Rule::one_of({"cfd", "none", "constant", "quasi_steady"}),
      "Source of the aerodynamic wrench: the flow solver, none, the constant values below, or the quasi-steady "
      "blade-element model of the wings (fliers; `quasi_steady` below).");
    v("constant_force", constant_force, "N", Rule::any(), "Force for `constant`, global axes.");
    v("constant_torque", constant_torque, "N m", Rule::any(), "Torque about the CM for `constant`, body axes.");
    v("substeps", substeps, "", Rule::range(1, 100000), "RK4 sub-steps N per flow step (dt_dyn = dt / N).");
    v("wrench_interpolation", wrench_interpolation, "", Rule::one_of({"hold", "linear"}),
      "Wrench over a flow step: held at its last value, or linear between the last two flow levels.");
    v("frozen", frozen, "", Rule::one_of({"x", "y", "z", "roll", "pitch", "yaw"}).sizes(0, 6),
      "Degrees of freedom held fixed (e.g. [y, roll, yaw] for longitudinal motion only).");
    v("initial", initial, "", Rule::any(), "Initial state.");
    v("quasi_steady", quasi_steady, "", Rule::any(), "Parameters of aerodynamics: quasi_steady.");
    v("disturbance", disturbance, "", Rule::any(),
      "An extra wrench added to the aerodynamic one in free phases over [start, start + duration) (rigid-body and "
      "quasi-steady runs; with the CFD not yet).");
  }
};

/// `control`: the cycle-by-cycle hover controller of a flier (docs/control.md).
struct ControlConfig {
  std::string mode = "none";
  std::int64_t from_cycle = 6;
  std::vector<double> trim;
  double input_weight = 1.0;
  double integral_weight = 0.1;
  Vec3 max_step_deg{5.0, 5.0, 10.0};
  std::int64_t extra_delay_cycles = 0;
  std::array<double, 2> amplitude_bounds_deg{100.0, 165.0};
  std::array<double, 2> mean_positional_bounds_deg{-20.0, 20.0};
  std::array<double, 2> aspa_bounds_deg{30.0, 70.0};
  std::array<double, 2> stroke_extremes_deg{-75.0, 80.0};

  template <class V>
  void fields(V& v) {
    v("mode", mode, "", Rule::one_of({"none", "lqr"}),
      "`lqr`: set amplitude, mean positional angle and ASPA of every cycle from the cycle before (discrete LQR on "
      "the quasi-steady model's averaged plant about trim, one cycle of delay, integral action on pitch, x and z).");
    v("from_cycle", from_cycle, "", Rule::range(2, 1000000),
      "The first cycle the controller sets; it measures the cycle before (the paper's free flight: 6).");
    v("trim", trim, "deg", Rule::any().sizes(0, 3),
      "The trim [amplitude, mean_positional, aspa] to control about; empty: solved on the quasi-steady model.");
    v("input_weight", input_weight, "", Rule::range(1e-6, 1e6), "LQR weight of the inputs (per degree) against the states.");
    v("integral_weight", integral_weight, "", Rule::range(0.0, 1e3), "LQR weight of the integrators against their states.");
    v("max_step_deg", max_step_deg, "deg", Rule::range(0.0, 90.0), "Largest change per cycle of each input.");
    v("extra_delay_cycles", extra_delay_cycles, "", Rule::range(0, 5),
      "Cycles by which each decision is applied later than designed for (a robustness test; 0: the next cycle).");
    v("amplitude_bounds_deg", amplitude_bounds_deg, "deg", Rule::range(1.0, 359.0), "Bounds of the amplitude.");
    v("mean_positional_bounds_deg", mean_positional_bounds_deg, "deg", Rule::range(-180.0, 180.0),
      "Bounds of the mean positional angle.");
    v("aspa_bounds_deg", aspa_bounds_deg, "deg", Rule::range(-180.0, 180.0), "Bounds of the ASPA.");
    v("stroke_extremes_deg", stroke_extremes_deg, "deg", Rule::range(-180.0, 180.0),
      "Bounds of the stroke's extremes, mean_positional -+ amplitude/2: the mean is held where the smallest amplitude "
      "fits, then the amplitude is cut (the shipped fly's wings cross its body's grid near -90 deg; its tethered "
      "stroke spans -57 to 75 deg).");
  }
};

/// One phase of a flier run.
struct PhaseConfig {
  std::string name;
  std::string mode = "free";
  std::int64_t until_cycle = 1;

  template <class V>
  void fields(V& v) {
    v("name", name, "", Rule::name().must(), "Phase name (appears in logs and snapshots).");
    v("mode", mode, "", Rule::one_of({"tethered", "free"}).must(),
      "`tethered`: the body is held fixed and only the flow is solved; `free`: flow and rigid body coupled.");
    v("until_cycle", until_cycle, "", Rule::at_least(1).must(), "The phase ends at t/T = until_cycle.");
  }
};

/// `output.snapshots`.
struct SnapshotConfig {
  std::int64_t every_steps = 0;
  std::int64_t every_cycles = 0;
  std::int64_t keep = 3;

  template <class V>
  void fields(V& v) {
    v("every_steps", every_steps, "", Rule::nonnegative(),
      "Write a snapshot every this many steps and at the end (0: only on a stop signal, and at the end of a "
      "steady run). docs/snapshots.md.");
    v("every_cycles", every_cycles, "", Rule::nonnegative(),
      "Flier cases: write a snapshot at the end of every this many cycles (0: never).");
    v("keep", keep, "", Rule::at_least(1), "Number of most recent snapshots kept on disk.");
  }
};

/// A point probe.
struct ProbeConfig {
  std::string name;
  Vec3 point{0.0, 0.0, 0.0};

  template <class V>
  void fields(V& v) {
    v("name", name, "", Rule::name().must(), "Probe name.");
    v("point", point, "L_ref", Rule::any().must(), "Where p, u, v, w are sampled.");
  }
};

/// A line probe.
struct LineConfig {
  std::string name;
  Vec3 start{0.0, 0.0, 0.0};
  Vec3 end{0.0, 0.0, 0.0};
  std::int64_t points = 101;

  template <class V>
  void fields(V& v) {
    v("name", name, "", Rule::name().must(), "Line name: output/lines/NAME.csv.");
    v("start", start, "L_ref", Rule::any().must(), "First point.");
    v("end", end, "L_ref", Rule::any().must(), "Last point.");
    v("points", points, "", Rule::range(2, 1000000), "Number of sample points.");
  }
};

/// `output`: what is written where.
struct OutputConfig {
  std::string directory;
  std::int64_t timeseries_every_steps = 1;
  double progress_interval_s = 10.0;
  SnapshotConfig snapshots;
  std::int64_t sample_every_steps = 0;
  std::vector<ProbeConfig> probes;
  std::vector<LineConfig> lines;

  template <class V>
  void fields(V& v) {
    v("directory", directory, "", Rule::any(),
      "Output folder (default output/CASE_NAME; --output overrides it).");
    v("timeseries_every_steps", timeseries_every_steps, "", Rule::at_least(1),
      "One row of timeseries.csv every this many steps.");
    v("progress_interval_s", progress_interval_s, "s", Rule::nonnegative(),
      "Wall-clock seconds between progress lines (percent done, ETA).");
    v("snapshots", snapshots, "", Rule::any(), "HDF5 snapshots.");
    v("sample_every_steps", sample_every_steps, "", Rule::nonnegative(),
      "Sample probes and lines every this many steps (0: only at the end).");
    v("probes", probes, "", Rule::any(), "Point probes: output/probes.csv.");
    v("lines", lines, "", Rule::any(), "Line probes: output/lines/NAME.csv.");
  }
};

/// The whole case file.
struct CaseConfig {
  CaseSection case_;
  FluidConfig fluid;
  TimeConfig time;
  std::optional<FlowConfig> flow;
  std::optional<GridConfig> grid;
  std::optional<FlierConfig> flier;
  std::optional<SolidConfig> solid;
  std::optional<KinematicsConfig> kinematics;
  std::optional<DynamicsConfig> dynamics;
  std::vector<PhaseConfig> phases;
  std::optional<ControlConfig> control;
  OutputConfig output;

  template <class V>
  void fields(V& v) {
    v("case", case_, "", Rule::any().must(), "What is simulated.");
    v("fluid", fluid, "", Rule::any(), "The fluid.");
    v("time", time, "", Rule::any(), "Time stepping and run length.");
    v("flow", flow, "", Rule::any(), "Flow-solver parameters (flier, solid and flow cases).");
    v("grid", grid, "", Rule::any(), "The grid blocks (flier, solid and flow cases).");
    v("flier", flier, "", Rule::any(), "The flier's mass properties (flier and rigid_body cases).");
    v("solid", solid, "", Rule::any(), "The free solid's shape, size and density (solid cases).");
    v("kinematics", kinematics, "", Rule::any(), "Wing kinematics (flier cases).");
    v("dynamics", dynamics, "", Rule::any(), "The rigid body (flier, solid and rigid_body cases).");
    v("phases", phases, "", Rule::any(), "Flier cases: the run's phases in order, e.g. tethered then free.");
    v("control", control, "", Rule::any(), "Flier cases: the cycle-by-cycle hover controller (docs/control.md).");
    v("output", output, "", Rule::any(), "Outputs.");
  }
};

}  // namespace freeflight::config

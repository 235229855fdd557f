// The wing-body junction watch (app/junction): the closest approach of two walls sampled by their
// nodes against an exact gap, and the shipped fly's wing roots, which stay clear of the body through the
// stroke (the premise of docs/overset.md's junction study; measured there from the runs' snapshots).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "freeflight/app/flier_coupling.hpp"
#include "freeflight/app/grids.hpp"
#include "freeflight/app/junction.hpp"
#include "freeflight/app/setup.hpp"
#include "freeflight/config/derived.hpp"
#include "freeflight/config/loader.hpp"
#include "freeflight/grid/generators.hpp"

using namespace freeflight;
using core::Vec3;

// Two spheres of radii 1 and 0.5 whose centres are 1.8 apart: their walls are 0.3 apart. The nodes lie
// on the spheres, so no two are closer than 0.3, and the closest pair is within a wall cell of it.
TEST(Junction, TwoSpheresComeAsCloseAsTheirWallsWithinAWallCell) {
  const grid::Block a = grid::make_sphere("a", {41, 21, 5}, 2, 1.0, 2.0, 0.05);
  const grid::Block b = grid::make_sphere("b", {41, 21, 5}, 2, 0.5, 1.0, 0.05);
  std::vector<Vec3> xa = app::wall_nodes(a, 4), xb = app::wall_nodes(b, 4);
  EXPECT_EQ(xa.size(), 40u * 21u);                                             // the periodic seam once
  for (auto& x : xb) x += Vec3(0.3, 1.2, std::sqrt(1.8 * 1.8 - 0.09 - 1.44));  // any direction
  const double d = app::closest_approach(xa, xb);
  const double cell = 2.0 * M_PI * 1.0 / 40.0;  // the larger sphere's widest wall cell (at its equator)
  EXPECT_GE(d, 0.3 - 1e-12);
  EXPECT_LT(d, 0.3 + cell);
  EXPECT_LT(app::closest_approach(xa, {Vec3(0.0, 0.0, 0.0)}), 1.0 + 1e-12);  // a single node: its distance
}

namespace {
struct Approach {
  double body_gap, body_phase, wing_gap;  // closest body-wing walls [c_m] and t/T mod 1 there; wing-wing [c_m]
};

// The shipped wings (33 x 35 x 13 grids, the hinge of tethered.yaml) over tethered cycle 5 at 40 phases with the
// given overrides: the closest approaches of their walls, checking on the way that no wall node enters another
// solid. The background is coarsened: it does not move and holds no wall.
Approach stroke_approach(const std::vector<std::string>& sets) {
  const std::string file = std::string(FREEFLIGHT_SOURCE_DIR) + "/cases/drosophila/tethered.yaml";
  std::vector<config::Override> o{config::parse_override("grid.blocks[0].dims=[25,30,21]")};
  for (const auto& s : sets) o.push_back(config::parse_override(s));
  const config::CaseConfig c = config::load_case(config::read_case_file(file), o);
  const config::Derived d = config::derive(c);
  const auto made = app::build_grids(c, d, "");
  app::FlowSystem f(c, made, app::flow_params(*c.flow, d.reynolds));
  std::vector<config::Attachment> attached;
  for (const auto& b : c.grid->blocks) attached.push_back(config::attachment(b));
  const app::FlierUnits u = app::flier_units(c, d);
  const kinematics::FlierPose pose = app::make_flier_pose(c, d);
  const auto start = pose.global(c.time.start, app::initial_cm_frame(c));
  const dynamics::RigidBody body = app::make_rigid_body(c);
  const dynamics::RigidState s = app::make_initial_state(c, body);
  app::JunctionWatch watch(f);
  EXPECT_EQ(watch.pairs().size(), 3u);  // body-right, body-left, right-left
  constexpr int kPhases = 40;
  for (int m = 0; m < kPhases; ++m) {
    const double t = (4.0 + m / double(kPhases)) * d.period;
    app::place_flier_blocks(f, pose, start, attached, t, app::cm_frame(body, s, {}, false), u);
    f.moved("in the test");
    watch.record(f, m, t / d.period);
  }
  Approach a{1e30, 0.0, 1e30};
  for (const auto& p : watch.pairs()) {
    EXPECT_EQ(p.inside, 0) << p.a << " " << p.b;
    if (f.block(p.a).name() == "body") {
      if (p.closest < a.body_gap) a.body_gap = p.closest, a.body_phase = std::fmod(p.t_over_T, 1.0);
    } else {
      a.wing_gap = std::min(a.wing_gap, p.closest);
    }
  }
  const auto lines = watch.report(f);
  EXPECT_EQ(lines.size(), 3u);
  for (const auto& l : lines) std::printf("%s\n", l.c_str());
  if (!lines.empty()) {
    EXPECT_NE(lines[0].find("no wall node inside the other solid"), std::string::npos) << lines[0];
  }
  return a;
}
}  // namespace

// On the paper's Table 3 row the wing walls come no closer to the body's than 0.2 c_m (wall nodes; 0.227 c_m at
// t/T = 4.56 from the snapshots of the tethered run, docs/overset.md) and the wings stay more than a chord apart.
// On the shipped row (the CFD trim, 163.31 deg of amplitude) the stroke reaches further: 0.191 c_m from the body
// at the same phase and 0.524 c_m between the wings at the reversal that begins the cycle (1.14 on the paper's row), measured here; still no wall inside.
TEST(Junction, TheShippedWingRootsStayClearOfTheBodyThroughTheStroke) {
  const Approach paper =
      stroke_approach({"kinematics.schedule[0]={cycles: [1, 5], amplitude: 132.5, mean_positional: 8.0, aspa: 50.0}"});
  EXPECT_GT(paper.body_gap, 0.20);
  EXPECT_LT(paper.body_gap, 0.25);
  EXPECT_NEAR(paper.body_phase, 0.56, 0.05);  // where the snapshots put it
  EXPECT_GT(paper.wing_gap, 1.0);             // the wings do not clap
  const Approach trim = stroke_approach({});
  EXPECT_GT(trim.body_gap, 0.17);
  EXPECT_LT(trim.body_gap, paper.body_gap);  // the larger stroke comes closer
  EXPECT_NEAR(trim.body_phase, 0.56, 0.05);
  EXPECT_GT(trim.wing_gap, 0.45);
  EXPECT_LT(trim.wing_gap, paper.wing_gap);
}

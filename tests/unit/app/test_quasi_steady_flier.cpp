// The quasi-steady model on the shipped fly (cases/drosophila/tethered.yaml) through the code the run
// calls (app::QuasiSteadyWrench): the cycle-mean vertical force scales with the stroke amplitude
// squared (control.md 7.2), the symmetric wings give no side force, roll or yaw torque, and the
// translational lift's cycle mean is about the weight.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "freeflight/app/quasi_steady.hpp"
#include "freeflight/app/setup.hpp"
#include "freeflight/config/loader.hpp"
#include "freeflight/kinematics/geometry.hpp"
#include "freeflight/kinematics/pose.hpp"

using namespace freeflight;
using core::Vec3;

namespace {

config::CaseConfig shipped(const std::vector<std::string>& sets) {
  const std::string path = std::string(FREEFLIGHT_SOURCE_DIR) + "/cases/drosophila/tethered.yaml";
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  std::vector<config::Override> o;
  o.push_back(config::parse_override("dynamics.aerodynamics=quasi_steady"));
  for (const auto& s : sets) o.push_back(config::parse_override(s));
  return config::load_case({path, text.str()}, o);
}

/// Cycle means over the second wingbeat of the tethered (held) fly: force (N) and torque (N m, body axes).
dynamics::Wrench cycle_mean(const config::CaseConfig& c) {
  const config::Derived d = config::derive(c);
  const dynamics::RigidBody body = app::make_rigid_body(c);
  const dynamics::RigidState s = app::make_initial_state(c, body);
  const app::QuasiSteadyWrench qs(c, d, body);
  constexpr int n = 800;
  dynamics::Wrench mean;
  for (int i = 0; i < n; ++i) {
    const dynamics::Wrench w = qs(d.period * (1.0 + (i + 0.5) / n), s, false, {});
    mean.F_G += w.F_G / n, mean.N_B += w.N_B / n;
  }
  return mean;
}

}  // namespace

TEST(QuasiSteadyFlier, VerticalForceScalesWithTheAmplitudeSquared) {
  const auto base = shipped({});
  const double f0 = cycle_mean(base).F_G.z(), phi0 = base.kinematics->schedule.front().amplitude;
  for (double phi : {phi0 - 5.0, phi0 + 5.0}) {
    const auto c = shipped({"kinematics.schedule[0].amplitude=" + std::to_string(phi)});
    const double ratio = cycle_mean(c).F_G.z() / f0, expected = (phi / phi0) * (phi / phi0);
    EXPECT_NEAR(ratio / expected, 1.0, 0.05) << phi;
  }
}

TEST(QuasiSteadyFlier, TheTranslationalForceIsExactlyQuadraticInTheAmplitudeFarApart) {
  // With no elevation the strips move in the stroke plane, their direction and so their angle of attack do not
  // change with the amplitude, and the translational force is 1/2 rho C U^2 with U proportional to the amplitude:
  // F(0.5 phi0) / F(phi0) = 0.25 and F(1.1 phi0) / F(phi0) = 1.21 (Phi or Phi^3 would give 0.5 / 1.1 or
  // 0.125 / 1.331). The body is fixed while tethered, so the hinge does not move. Measured 0.250044 and 1.209960:
  // 4e-5 from the square, a small part the amplitude does not scale (not traced); limit 1e-3. The mean
  // horizontal force is a near-cancellation of the half-strokes' drag and is not compared.
  const std::vector<std::string> translational = {"dynamics.quasi_steady.rotational=false",
                                                  "dynamics.quasi_steady.added_mass=false",
                                                  "kinematics.fourier.elevation={a: [0, 0, 0, 0], b: [0, 0, 0, 0]}"};
  const auto base = shipped(translational);
  const double phi0 = base.kinematics->schedule.front().amplitude;
  const dynamics::Wrench w0 = cycle_mean(base);
  for (double k : {0.5, 1.1}) {
    auto keys = translational;
    keys.push_back("kinematics.schedule[0].amplitude=" + std::to_string(k * phi0));
    const auto c = shipped(keys);
    const double scale = c.kinematics->schedule.front().amplitude / phi0;
    const dynamics::Wrench w = cycle_mean(c);
    EXPECT_NEAR(w.F_G.z() / w0.F_G.z(), scale * scale, 1e-3) << k;
  }
}

TEST(QuasiSteadyFlier, SymmetricWingsGiveNoLateralForceOrTorque) {
  const auto w = cycle_mean(shipped({}));
  EXPECT_NEAR(w.F_G.y(), 0.0, 1e-12 * w.F_G.norm());
  EXPECT_NEAR(w.N_B.x(), 0.0, 1e-12 * w.N_B.norm());
  EXPECT_NEAR(w.N_B.z(), 0.0, 1e-12 * w.N_B.norm());
}

TEST(QuasiSteadyFlier, TheCycleMeanLiftIsAboutTheWeight) {
  // Translational force alone, in the horizontal stroke plane of the shipped case at the paper's Table 3 row (the
  // shipped row is the CFD trim's, whose larger amplitude carries about 1.5 W on this model). The paper chose its
  // kinematics for hover; a separate estimate (1/2 rho C_L U^2 over the planform's strips with U = r
  // dphi/dt of the scaled positional angle, alpha = 90 deg - |feathering|, the elevation left out), computed
  // below, gives 0.9564 W. The model (1.0902 W measured, the body fixed while tethered) must carry the weight
  // within 20%, and lie within 20% of the estimate (14% above it: the elevation's share of the strips' speed and
  // the angle of attack's change with the velocity's direction, which the estimate leaves out).
  const auto c = shipped({"dynamics.quasi_steady.rotational=false", "dynamics.quasi_steady.added_mass=false",
                          "kinematics.schedule[0]={cycles: [1, 5], amplitude: 132.5, mean_positional: 8.0, aspa: 50.0}"});
  const double weight = c.flier->mass * c.flier->gravity;
  const double fz = cycle_mean(c).F_G.z();
  // The paper's kinematics were chosen for hover; the Robofly coefficients carry it within 20%.
  EXPECT_NEAR(fz / weight, 1.0, 0.2);
  // The separate estimate, by blade elements here: the planform's chords at 200 span stations, the scheduled
  // positional rate and feathering of the second wingbeat (800 instants), Dickinson et al.'s C_L(alpha).
  const config::Derived d = config::derive(c);
  const kinematics::FlierPose pose = app::make_flier_pose(c, d);
  const kinematics::PlanformSections sections(kinematics::MaedaPlanform{});
  const double L = *c.flier->wing_length / kinematics::MaedaPlanform().tip(), rho = c.fluid.density;
  constexpr int strips = 200, n = 800;
  double moment = 0.0;  // sum of c r^2 dr over the span (m^4)
  const double y0 = sections.y_min(), dy = (sections.y_max() - y0) / strips;
  for (int k = 0; k < strips; ++k) {
    const double y = y0 + (k + 0.5) * dy;
    const auto e = sections.at(y);
    if (e.hit) moment += (e.x_max - e.x_min) * L * (y * L) * (y * L) * dy * L;
  }
  double estimate = 0.0;
  for (int i = 0; i < n; ++i) {
    const kinematics::WingAngles a = pose.kinematics().at(d.period * (1.0 + (i + 0.5) / n));
    const double alpha = 90.0 - std::abs(a.feathering.value) * 180.0 / 3.14159265358979323846;
    const double cl = 0.225 + 1.58 * std::sin((2.13 * alpha - 7.20) * 3.14159265358979323846 / 180.0);
    estimate += 2.0 * 0.5 * rho * cl * a.positional.d1 * a.positional.d1 * moment / n;  // both wings
  }
  std::printf("quasi-steady translational lift at Table 3's row: %.4f W (a blade-element estimate without the elevation "
              "%.4f W)\n", fz / weight, estimate / weight);
  EXPECT_NEAR(fz / estimate, 1.0, 0.2);
}

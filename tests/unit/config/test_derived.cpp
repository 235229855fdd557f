// Derived quantities against the paper's Table 2 and their definitions (eqs. 1-3).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>

#include "freeflight/config/derived.hpp"
#include "freeflight/config/loader.hpp"

using namespace freeflight;

namespace {
// The shipped tethered case; `paper_row` puts Table 3's tethered amplitude (132.5 deg) back in place of the CFD
// trim's (163.31), on which Table 2's u_ref, Re and k are based.
config::CaseConfig tethered(bool paper_row = false) {
  const auto p = std::filesystem::path(FREEFLIGHT_SOURCE_DIR) / "cases" / "drosophila" / "tethered.yaml";
  std::vector<config::Override> o;
  if (paper_row) o.push_back(config::parse_override("kinematics.schedule[0].amplitude=132.5"));
  return config::load_case(config::read_case_file(p.string()), o);
}
}  // namespace

TEST(Derived, PaperTable2ReferenceValues) {
  const auto d = config::derive(tethered(true));
  // The paper prints u_ref = 2.41 m/s, Re = 129, k = 0.23.
  EXPECT_NEAR(d.u_ref, 2.41, 0.005);
  EXPECT_EQ(std::lround(d.reynolds), 129);
  EXPECT_NEAR(d.reduced_frequency, 0.23, 0.005);
  // And by their definitions, eqs. (1)-(3).
  const double phi = 132.5 * std::numbers::pi / 180.0;
  const double u = 2.0 * phi * 2.39e-3 * 218.0;
  EXPECT_NEAR(d.u_ref, u, 1e-12 * u);
  EXPECT_NEAR(d.reynolds, 0.8e-3 * u / 1.5e-5, 1e-9);
  EXPECT_NEAR(d.reduced_frequency, std::numbers::pi * 218.0 * 0.8e-3 / u, 1e-12);
  // The shipped amplitude, the CFD trim's, by the same definitions.
  const auto shipped = config::derive(tethered());
  const double u_trim = 2.0 * (163.31 * std::numbers::pi / 180.0) * 2.39e-3 * 218.0;
  EXPECT_NEAR(shipped.u_ref, u_trim, 1e-12 * u_trim);
  EXPECT_NEAR(shipped.reynolds, 0.8e-3 * u_trim / 1.5e-5, 1e-9);
}

TEST(Derived, NonDimensionalMassPropertiesAndTime) {
  const auto d = config::derive(tethered());
  const double rho = 1.225, L = 0.8e-3, u = d.u_ref;
  EXPECT_NEAR(d.mass_nd, 0.96e-6 / (rho * L * L * L), 1e-9);
  EXPECT_NEAR(d.inertia_nd[1], 1.12e-12 / (rho * std::pow(L, 5)), 1e-9);
  EXPECT_NEAR(d.gravity_nd, 9.80665 * L / (u * u), 1e-15);
  EXPECT_NEAR(d.period, 1.0 / 218.0, 1e-15);
  EXPECT_NEAR(d.dt_case, d.period / 400.0, 1e-18);
  EXPECT_EQ(d.steps, 2000);  // 5 cycles at 400 steps per cycle
  EXPECT_NEAR(d.cycles, 5.0, 1e-12);
}

TEST(Derived, GridPointsOfTable1AndMemoryEstimate) {
  const auto d = config::derive(tethered());
  EXPECT_EQ(d.grid_points, 61 * 69 * 53 + 33 * 33 * 9 + 2 * 33 * 35 * 13);
  const std::int64_t ghosts = 65 * 73 * 57 + 37 * 37 * 13 + 2 * 37 * 39 * 17;
  EXPECT_EQ(d.grid_points_with_ghosts, ghosts);
  // Overset: the tiles' share, split over the ranks (with the Anderson mixer's 2 x 15 + 4 vectors of 4 unknowns
  // at the near tiles' share of the points), and what every rank holds.
  const double mixer = config::kAndersonNearShare * 4.0 * (2 * 15 + 4);
  EXPECT_DOUBLE_EQ(d.memory_bytes, static_cast<double>(ghosts) * (config::kTileDoublesPerPoint + mixer) * 8.0);
  // Every rank: the process, the background held as grid lines, the body's and wings' geometry.
  const double lines = 65.0 * 73 * 57, other = static_cast<double>(ghosts) - lines;
  EXPECT_DOUBLE_EQ(d.memory_bytes_every_rank, config::kEveryRankBaseBytes + lines * config::kLinesBytesPerPoint +
                                                  other * config::kReplicatedDoublesPerPoint * 8.0);
  EXPECT_NEAR(d.memory_bytes_every_rank / (1024.0 * 1024.0), 71.8, 0.1 * 71.8);  // measured (the fit at 1-4 ranks)
}

TEST(Derived, StepsOverrideShortensTheRun) {
  auto c = config::load_case(
      config::read_case_file((std::filesystem::path(FREEFLIGHT_SOURCE_DIR) / "cases/drosophila/tethered.yaml").string()),
      {config::parse_override("time.steps=20")});
  const auto d = config::derive(c);
  EXPECT_EQ(d.steps, 20);
  EXPECT_NEAR(d.cycles, 20.0 / 400.0, 1e-12);
}

TEST(Derived, ASolidsUnitsAreItsDiameterAndGravitationalSpeed) {
  const auto p = std::filesystem::path(FREEFLIGHT_SOURCE_DIR) / "cases" / "validation" / "settling_sphere.yaml";
  auto c = config::load_case(config::read_case_file(p.string()), {});
  const auto d = config::derive(c);
  const double D = 0.015, u = std::sqrt((1120.0 / 960.0 - 1.0) * 9.81 * D);
  EXPECT_NEAR(d.u_ref, u, 1e-14);
  EXPECT_NEAR(d.t_ref, D / u, 1e-14);
  EXPECT_NEAR(d.reynolds, u * D / 6.0417e-5, 1e-9);
  EXPECT_NEAR(d.dt_flow, 0.004 / (D / u), 1e-12);
  EXPECT_EQ(d.steps, 300);
  EXPECT_NEAR(d.mass_nd, 1120.0 / 960.0 * std::numbers::pi / 6.0, 1e-14);
  EXPECT_NEAR(d.gravity_nd, 9.81 * D / (u * u), 1e-12);  // = 1 / (rho_s / rho - 1) = 6
  c.solid->reference_speed = 0.128;
  EXPECT_NEAR(config::derive(c).reynolds, 0.128 * D / 6.0417e-5, 1e-9);
}

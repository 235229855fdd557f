// The shipped cases: they load, they say what the paper says, and the key reference is current.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "freeflight/config/derived.hpp"
#include "freeflight/config/loader.hpp"

using namespace freeflight;
namespace fs = std::filesystem;

namespace {
const fs::path kCases = fs::path(FREEFLIGHT_SOURCE_DIR) / "cases";
// The CFD trim of the shipped tethered fly (docs/results.md, "The CFD trim"): amplitude, mean positional angle,
// ASPA [deg], shipped in the three cases in place of Table 3's tethered row.
constexpr double kTrim[3] = {163.31, 8.61, 49.16};

config::CaseConfig load_file(const fs::path& p, const std::vector<std::string>& sets = {}) {
  std::vector<config::Override> o;
  for (const auto& s : sets) o.push_back(config::parse_override(s));
  return config::load_case(config::read_case_file(p.string()), o);
}

std::vector<fs::path> shipped_cases() {
  std::vector<fs::path> out;
  for (const auto& e : fs::recursive_directory_iterator(kCases)) {
    if (e.path().extension() == ".yaml") out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}
}  // namespace

TEST(ShippedCases, EveryCaseLoadsAndRoundTrips) {
  const auto cases = shipped_cases();
  ASSERT_GE(cases.size(), 3u);
  for (const auto& p : cases) {
    SCOPED_TRACE(p.string());
    config::CaseConfig c;
    ASSERT_NO_THROW(c = load_file(p));
    const std::string once = config::to_yaml(c);
    const auto again = config::load_case(config::CaseSource{"resolved", once}, {});
    EXPECT_EQ(config::to_yaml(again), once);
  }
}

TEST(ShippedCases, DrosophilaMatchesThePaperTables) {
  for (const char* name : {"tethered.yaml", "case1.yaml", "case2.yaml"}) {
    SCOPED_TRACE(name);
    const auto c = load_file(kCases / "drosophila" / name);
    // Table 2.
    EXPECT_DOUBLE_EQ(*c.flier->mean_chord, 0.80e-3);
    EXPECT_DOUBLE_EQ(*c.flier->wing_length, 2.39e-3);
    EXPECT_DOUBLE_EQ(c.kinematics->frequency, 218.0);
    EXPECT_DOUBLE_EQ(c.flier->mass, 0.96e-6);
    EXPECT_DOUBLE_EQ(c.flier->inertia[0], 7.08e-14);
    EXPECT_DOUBLE_EQ(c.flier->inertia[1], 1.12e-12);
    EXPECT_DOUBLE_EQ(c.flier->inertia[2], 1.10e-12);
    EXPECT_DOUBLE_EQ(c.flier->gravity, 9.80665);
    EXPECT_DOUBLE_EQ(c.fluid.density, 1.225);
    EXPECT_DOUBLE_EQ(c.fluid.kinematic_viscosity, 1.5e-5);
    // Table 1.
    const auto& b = c.grid->blocks;
    ASSERT_EQ(b.size(), 4u);
    const std::array<std::int64_t, 3> body{33, 33, 9}, wing{33, 35, 13}, background{61, 69, 53};
    EXPECT_EQ(*b[0].dims, background);
    EXPECT_EQ(*b[1].dims, body);
    EXPECT_EQ(*b[2].dims, wing);
    EXPECT_EQ(*b[3].dims, wing);
    // Tethered phase: cycles 1-5 (Table 3) at the CFD trim in place of Table 3's 132.5, 8.0, 50.
    EXPECT_EQ(c.phases.front().mode, "tethered");
    EXPECT_EQ(c.phases.front().until_cycle, 5);
    const auto& row = c.kinematics->schedule.front();
    EXPECT_EQ(row.cycles[0], 1);
    EXPECT_DOUBLE_EQ(row.amplitude, kTrim[0]);
    EXPECT_DOUBLE_EQ(row.mean_positional, kTrim[1]);
    EXPECT_DOUBLE_EQ(row.aspa, kTrim[2]);
  }
}

// Case 2 is Table 3's changes from its tethered row, added to the CFD trim.
TEST(ShippedCases, Case2ScheduleIsTable3AboutTheTrim) {
  const auto c = load_file(kCases / "drosophila" / "case2.yaml");
  struct Row {
    int first, last;
    double amplitude, mean, aspa;
  };
  const Row table3[] = {{1, 5, 132.5, 8.0, 50.0}, {6, 6, 137.5, 11.7, 62.0}, {7, 7, 144.0, 6.5, 50.0},
                        {8, 8, 134.3, 7.6, 47.0}, {9, 12, 136.5, 8.0, 47.0}};
  const auto& s = c.kinematics->schedule;
  ASSERT_EQ(s.size(), 5u);
  for (std::size_t i = 0; i < 5; ++i) {
    EXPECT_EQ(s[i].cycles[0], table3[i].first);
    EXPECT_EQ(s[i].cycles[1], table3[i].last);
    EXPECT_NEAR(s[i].amplitude, kTrim[0] + table3[i].amplitude - table3[0].amplitude, 1e-9);
    EXPECT_NEAR(s[i].mean_positional, kTrim[1] + table3[i].mean - table3[0].mean, 1e-9);
    EXPECT_NEAR(s[i].aspa, kTrim[2] + table3[i].aspa - table3[0].aspa, 1e-9);
  }
  ASSERT_EQ(c.phases.size(), 2u);
  EXPECT_EQ(c.phases[1].mode, "free");
  EXPECT_EQ(c.phases[1].until_cycle, 12);
}

// A body-fitted block of 2 points in k (the wall and the outer boundary, nothing between) is refused naming the key;
// it had looped for ever in the wall-normal distribution, even in --dry-run (issue 43 item 1).
TEST(ShippedCases, ABodyFittedBlockNeedsThreePointsInK) {
  for (const auto& [file, block] : {std::pair{"drosophila/tethered.yaml", 1}, {"drosophila/tethered.yaml", 2},
                                    {"validation/sphere_re100_coarse.yaml", 1}}) {
    SCOPED_TRACE(file);
    const std::string set = "grid.blocks[" + std::to_string(block) + "].dims=[33,35,2]";
    const std::string e = [&] {
      try {
        load_file(kCases / file, {set});
      } catch (const std::exception& x) {
        return std::string(x.what());
      }
      return std::string();
    }();
    EXPECT_NE(e.find("a body-fitted block needs at least 3 points in k"), std::string::npos) << e;
    EXPECT_NE(e.find("grid.blocks[" + std::to_string(block) + "].dims"), std::string::npos) << e;
  }
}

// An integer key beyond 32 bits is refused, not wrapped (issue 43 item 4: 2147483648 had become -2147483648
// sub-iterations, a frozen flow and exit 0; 4294967297 a cap of 1); the largest 32-bit value is accepted.
TEST(ShippedCases, IntegersBeyond32BitsAreRefusedNotWrapped) {
  const fs::path tethered = kCases / "drosophila" / "tethered.yaml";
  for (const char* v : {"2147483648", "4294967297", "9223372036854775807"}) {
    const std::string e = [&] {
      try {
        load_file(tethered, {std::string("flow.max_subiterations=") + v});
      } catch (const std::exception& x) {
        return std::string(x.what());
      }
      return std::string();
    }();
    EXPECT_NE(e.find(std::string("flow.max_subiterations = ") + v + ": must be in [1, 2147483647]"), std::string::npos)
        << e;
  }
  EXPECT_EQ(load_file(tethered, {"flow.max_subiterations=2147483647"}).flow->max_subiterations, 2147483647);
}

// Finite but absurd values are refused naming the key, where each had been accepted (issue 43 item 8): a Fourier
// coefficient of 1e308 (NaN angles), a frequency of 1e308 or 1e-300, a viscosity of 1e-300 (Re 2e297), a mass of
// 1e300, an inertia of 1e-300, principal moments that break the triangle inequality, a wing 1e9 wing lengths thick,
// an outer distance of 1e300, a wall spacing larger than the uniform one (it had been used as 0.125), and a time
// step of 1e308 (t = inf in the CSVs).
TEST(ShippedCases, AbsurdFiniteValuesAreRefusedNamingTheKey) {
  const struct {
    const char* file;
    std::vector<std::string> sets;
    const char* message;
  } cases[] = {
      {"drosophila/tethered.yaml", {"kinematics.fourier.positional.a=[1e308, 1.0]"}, "positional.a[0] = 1e308: must be in [-10, 10]"},
      {"drosophila/tethered.yaml", {"kinematics.frequency=1e308"}, "kinematics.frequency = 1e308: must be in [0.001, 100000]"},
      {"drosophila/tethered.yaml", {"kinematics.frequency=1e-300"}, "kinematics.frequency = 1e-300: must be in"},
      {"drosophila/tethered.yaml", {"fluid.kinematic_viscosity=1e-300"}, "Reynolds number 2.38e+297 is outside"},
      {"drosophila/tethered.yaml", {"flier.mass=1e300"}, "flier.mass: M / (rho c_m^3) = inf is outside"},
      {"drosophila/tethered.yaml", {"flier.inertia=[1e-300, 1e-13, 1e-13]"}, "flier.inertia[0]: J / (rho c_m^5)"},
      {"drosophila/tethered.yaml", {"flier.inertia=[1, 1, 5]"}, "moment 2 (5) exceeds the sum of the other two (2)"},
      {"drosophila/tethered.yaml", {"grid.blocks[2].wing.thickness=1e9"}, "wing.thickness = 1e9: must be in (0, 1]"},
      {"drosophila/tethered.yaml", {"grid.blocks[1].body.outer_distance=1e300"}, "outer_distance = 1e300: must be in (0, 1000]"},
      {"drosophila/tethered.yaml", {"grid.blocks[1].body.wall_spacing=5"}, "wall_spacing = 5 is larger than the uniform spacing 0.125"},
      {"verification/rigid_body_torque_free.yaml", {"time.dt=1e308", "time.steps=10"}, "the run's end inf must be finite"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.sets.front());
    const std::string e = [&] {
      try {
        const auto loaded = load_file(kCases / c.file, c.sets);
        config::derive(loaded);
      } catch (const std::exception& x) {
        return std::string(x.what());
      }
      return std::string();
    }();
    EXPECT_NE(e.find(c.message), std::string::npos) << e;
  }
}

TEST(ShippedCases, ScheduleMustCoverThePhases) {
  const auto e = [&] {
    try {
      load_file(kCases / "drosophila" / "case1.yaml", {"kinematics.schedule[0].cycles=[1, 10]"});
    } catch (const std::exception& x) {
      return std::string(x.what());
    }
    return std::string();
  }();
  EXPECT_NE(e.find("the schedule covers cycles 1..10, but the last phase runs until cycle 12"), std::string::npos) << e;
  const auto gap = [&] {
    try {
      load_file(kCases / "drosophila" / "case2.yaml", {"kinematics.schedule[2].cycles=[8, 8]"});
    } catch (const std::exception& x) {
      return std::string(x.what());
    }
    return std::string();
  }();
  EXPECT_NE(gap.find("kinematics.schedule[2].cycles starts at cycle 8, but the rows before end at cycle 6"),
            std::string::npos)
      << gap;
}

TEST(CaseReference, DocsFileIsCurrent) {
  std::ifstream in(fs::path(FREEFLIGHT_SOURCE_DIR) / "docs" / "case-reference.md");
  ASSERT_TRUE(in) << "docs/case-reference.md is missing";
  std::stringstream s;
  s << in.rdbuf();
  EXPECT_TRUE(s.str() == config::case_reference_markdown())
      << "docs/case-reference.md is out of date: regenerate it with\n"
         "  build/bin/freeflight --print-case-reference > docs/case-reference.md";
}

TEST(CaseReference, DocumentsEveryKeyWithUnitAndDefault) {
  const std::string md = config::case_reference_markdown();
  for (const char* key : {"`time.steps_per_cycle`", "`flier.inertia`", "`fluid.kinematic_viscosity`",
                          "`kinematics.schedule[].aspa`", "`grid.blocks[].boundaries.kmin.type`",
                          "`output.snapshots.keep`", "`output.lines[].points`", "`dynamics.initial.pitch_deg`"}) {
    EXPECT_NE(md.find(key), std::string::npos) << key;
  }
  EXPECT_NE(md.find("| `fluid.kinematic_viscosity` | number | m^2/s | 1.5e-05 | > 0 |"), std::string::npos);
}

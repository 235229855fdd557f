// `freeflight kinematics CASE`: the scheduled wing kinematics of a flier case as OUTPUT/kinematics.csv.
#include "freeflight/app/kinematics_export.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <numbers>

#include "freeflight/app/setup.hpp"
#include "freeflight/core/logger.hpp"
#include "freeflight/core/rotation.hpp"
#include "freeflight/io/timeseries.hpp"
#include "freeflight/parallel/environment.hpp"

namespace freeflight::app {
namespace {

constexpr double kRad2Deg = 180.0 / std::numbers::pi;

std::string path_in(const std::string& dir, const char* name) {
  return (std::filesystem::path(dir) / name).string();
}

/// The wing angles (positional, elevation, feathering) of a right-wing frame R_BW (body axes) at stroke
/// plane angle `aspa`, recovered from the frame itself (docs/frames.md: R_BW = Ry(ASPA) Rz(-phi)
/// Rx(-theta) Ry(-psi) R0): the span axis gives phi and theta, the rest psi.
std::array<double, 3> angles_of_frame(const core::Mat3& R_BW, double aspa) {
  core::Mat3 R0;
  R0.col(0) = core::Vec3::UnitZ(), R0.col(1) = -core::Vec3::UnitY(), R0.col(2) = core::Vec3::UnitX();
  const core::Mat3 R_SW = core::rot_y(aspa).transpose() * R_BW;
  const core::Vec3 span = R_SW.col(1);  // (-cos th sin ph, -cos th cos ph, sin th)
  const double theta = std::asin(std::clamp(span.z(), -1.0, 1.0)), phi = std::atan2(-span.x(), -span.y());
  const core::Mat3 A = core::rot_x(theta) * core::rot_z(phi) * R_SW * R0.transpose();  // Ry(-psi)
  return {phi, theta, -std::atan2(A(0, 2), A(0, 0))};
}

}  // namespace

int export_kinematics(const config::CaseConfig& c, const config::Derived& d, const std::string& out_dir) {
  auto& log = core::logger();
  const kinematics::FlierPose pose = make_flier_pose(c, d);
  const int cycles = pose.kinematics().schedule().last_cycle();
  const std::int64_t per_cycle = c.time.steps_per_cycle.value_or(200);
  const std::int64_t samples = per_cycle * cycles;
  if (parallel::world_rank() != 0) return 0;
  io::CsvWriter csv(
      path_in(out_dir, "kinematics.csv"),
      {"t", "t_over_T", "cycle", "right_positional_deg", "right_elevation_deg", "right_feathering_deg",
       "left_positional_deg", "left_elevation_deg", "left_feathering_deg", "positional_rate_deg_s",
       "elevation_rate_deg_s", "feathering_rate_deg_s", "aspa_deg", "aspa_rate_deg_s", "amplitude_deg",
       "mean_positional_deg", "body_offset_x", "body_offset_z", "body_offset_vx", "body_offset_vz"},
      "freeflight wing kinematics: t [s]; angles [deg] and rates [deg/s]; the left wing's angles are recovered "
      "from its own frame mirrored in the x'z' plane (equal to the right's when the frames are right); aspa = anatomical stroke plane angle; amplitude and mean_positional = the blended "
      "schedule parameters; body_offset = body reference point relative to the flier CM, body axes x' and z' [m], "
      "its velocity [m/s]");
  for (std::int64_t i = 0; i <= samples; ++i) {
    const double t = static_cast<double>(i) / static_cast<double>(per_cycle) * d.period;
    const kinematics::FlierLocalPose l = pose.local(t);
    const auto& a = l.angles;
    const kinematics::Parameters p = pose.kinematics().schedule().at(t);
    const double r = kRad2Deg;
    const core::Mat3 M = core::Vec3(1.0, -1.0, 1.0).asDiagonal();
    const auto left = angles_of_frame(M * l.left_wing.R * M, a.aspa.value);
    csv.row({t, t / d.period, std::floor(t / d.period + 1e-9) + 1.0, a.positional.value * r, a.elevation.value * r,
             a.feathering.value * r, left[0] * r, left[1] * r, left[2] * r,
             a.positional.d1 * r, a.elevation.d1 * r, a.feathering.d1 * r, a.aspa.value * r, a.aspa.d1 * r,
             p.amplitude.value * r, p.mean_positional.value * r, l.body.p.x(), l.body.p.z(), l.body.v.x(),
             l.body.v.z()});
  }
  csv.flush();
  log.info("kinematics: {} cycles, {} samples per cycle, wing mass fraction 2 m_w / M = {:.4g}; written to {}", cycles,
           per_cycle, pose.geometry().wing_mass_fraction, csv.path());
  return 0;
}

}  // namespace freeflight::app

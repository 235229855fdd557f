// The case's line and point probes (output.lines, output.probes): the solution interpolated at fixed
// points. Point probes go to OUTPUT/probes.csv at output.sample_every_steps; lines to
// OUTPUT/lines/NAME.csv at the end (NAME_stepN.csv when sampled during the run).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "freeflight/app/flow_system.hpp"
#include "freeflight/app/time_loop.hpp"

namespace freeflight::app {

/// Interpolation of the solution at fixed points. In a decomposed run each point is taken from the
/// lowest rank whose part (with one ghost cell towards its upper neighbours) holds it.
class Sampler {
 public:
  /// Located once (`relocate` false) or at every sample (points fixed in space under moving blocks).
  /// Throws core::InputError naming `what` for a point outside the grid.
  Sampler(const Locator& locate, std::vector<flow::Vec3> points, std::string what, bool relocate);
  /// (p, u, v, w) at every point, on every rank.
  std::vector<flow::State> sample(const FlowSystem& f);
  const std::vector<flow::Vec3>& points() const { return m_points; }

 private:
  void place(const Locator& locate);
  std::vector<flow::Vec3> m_points;
  std::vector<std::optional<std::pair<int, overset::Donor>>> m_cells;
  std::vector<double> m_owner;
  std::string m_what;
  Locator m_locate;  ///< set: locate again at every sample
};

class Probes {
 public:
  /// Opens probes.csv through `series` when the case has point probes.
  Probes(const config::CaseConfig& c, const FlowSystem& f, TimeSeries& series);
  /// Samples the probes (a row per probe) and writes the lines as NAME.csv, or NAME_stepN.csv when `tag`.
  void write(const FlowSystem& f, std::int64_t step, double t, bool tag);

 private:
  const config::CaseConfig& m_c;
  std::string m_dir;
  std::vector<Sampler> m_lines;
  std::unique_ptr<Sampler> m_probes;
  io::CsvWriter* m_probe_csv = nullptr;
};

}  // namespace freeflight::app

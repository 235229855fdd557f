// A run's snapshots (docs/snapshots.md): OUTPUT/snapshots/snapshot_STEP.h5, each with an XDMF file
// beside it, the time series OUTPUT/snapshots.xmf over the kept ones, the last `keep` kept; and the
// checks a restart makes of a snapshot against the case it continues.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "freeflight/config/case_config.hpp"
#include "freeflight/config/derived.hpp"
#include "freeflight/grid/block.hpp"
#include "freeflight/io/snapshot.hpp"

namespace freeflight::app {

class SnapshotSeries {
 public:
  SnapshotSeries(std::string out_dir, std::int64_t keep);
  /// Where the snapshot of `step` goes.
  std::string path(std::int64_t step) const;
  /// After a snapshot is committed (every rank calls, rank 0 writes): its XDMF, the index, the series,
  /// and the removal of the oldest beyond `keep`. Complete snapshots the index lost (a run killed
  /// after a rename) are listed again, damaged ones removed.
  void add(std::int64_t step, double time, const std::vector<io::XdmfBlock>& blocks);
  const std::string& out_dir() const { return m_out; }
  /// Removes what an interrupted run left half-written in the output folder and its snapshots/ (files
  /// named *.tmp or *.tmp.PID: a snapshot, XDMF or CSV being replaced when the run was killed); rank 0
  /// only, before the run writes anything. Returns their names.
  std::vector<std::string> remove_stale_temporaries() const;
  /// Removes the snapshots an earlier run left in snapshots/ (snapshot_NNNNNNNN.h5 and .xmf, index.csv, and the
  /// folder's snapshots.xmf): a fresh run (no --restart) overwrites that run's series, so its snapshots must not
  /// stay where they would be taken for this run's. Rank 0 only; returns the snapshot files removed.
  std::vector<std::string> remove_earlier_run() const;

 private:
  void adopt_orphans(std::vector<std::pair<std::int64_t, double>>& entries, std::int64_t step,
                     const std::vector<io::XdmfBlock>& blocks) const;
  std::string m_dir, m_out;
  std::int64_t m_keep;
};

/// Whether a file name is one of a snapshot series' own: snapshot_NNNNNNNN.h5 or its .xmf.
bool is_snapshot_name(const std::string& name);

/// "NAME ni nj nk; ..." of the grid (whole blocks): what a restart must find unchanged.
std::string block_list(const std::vector<grid::Block>& blocks);

/// The checks every restart makes (exit 2 with a message when the case cannot continue the snapshot):
/// the same case type, time mode and time step, the same block list (unless `other_grid`: the snapshot's
/// flow is interpolated onto this case's grids, --restart-interpolate), and a run end after the snapshot.
void check_restart(const io::SnapshotReader& r, const config::CaseConfig& c, const config::Derived& d,
                   const std::string& blocks, bool other_grid = false);

}  // namespace freeflight::app

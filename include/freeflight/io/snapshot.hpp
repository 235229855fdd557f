// HDF5 snapshots: one file per output time, written collectively by all ranks with parallel HDF5
// (MPI-IO), holding what a run needs to continue bit for bit. The layout is in docs/snapshots.md.
//
// Safety: a snapshot is written under NAME.tmp and renamed when complete, so a killed job never leaves
// a half file under the real name. Reading checks, before anything is used, that the file is HDF5, is a
// freeflight snapshot of a known format version, and that every dataset passes its Fletcher32
// checksum; any failure is a core::IoError (exit 4) naming the file and the problem.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace freeflight::io {

/// Version of the snapshot layout; a reader refuses files of another version.
inline constexpr int kSnapshotFormatVersion = 1;

/// The scalar header of a snapshot (root attributes).
struct SnapshotInfo {
  int format_version = kSnapshotFormatVersion;
  std::string code_version;  ///< freeflight version and git hash that wrote it
  std::string case_name, case_type;
  std::string case_yaml;      ///< the resolved case of the run that wrote it
  std::int64_t step = 0;      ///< steps done (iterations in steady mode)
  double time = 0.0;          ///< physical time after that step (case units)
  double dt = 0.0;            ///< time step (case units; 0 in steady mode)
  double cycle = 0.0;         ///< t / T for fliers, else 0
  std::string phase;          ///< flier phase the last step belonged to ("" otherwise)
  int time_levels = 0;        ///< flow: previous levels the time scheme holds (1: BDF1 next, 2: BDF2)
  int ranks = 1;              ///< ranks that wrote it
};

/// One rank's part of a block-shaped dataset: the global point counts and this rank's box, (i, j, k).
/// Data of a part is ordered with i fastest, then j, then k.
struct Hyperslab {
  std::array<int, 3> global{0, 0, 0};
  std::array<int, 3> begin{0, 0, 0};
  std::array<int, 3> count{0, 0, 0};
  std::size_t size() const { return std::size_t(count[0]) * std::size_t(count[1]) * std::size_t(count[2]); }
};

/// Whether a snapshot file could not be closed (its data could not reach the disk): HDF5 still holds
/// it, and finalizing MPI (which finalizes HDF5) would crash; the program then ends without it.
bool unclosed_files();

/// Writes one snapshot. Every call is collective over MPI_COMM_WORLD (all ranks, same order).
class SnapshotWriter {
 public:
  /// Creates `path`.tmp. Throws core::IoError when it cannot.
  explicit SnapshotWriter(const std::string& path);
  /// Without commit(): closes and deletes the temporary file.
  ~SnapshotWriter();
  SnapshotWriter(const SnapshotWriter&) = delete;
  SnapshotWriter& operator=(const SnapshotWriter&) = delete;

  void info(const SnapshotInfo& info);
  /// A block-shaped double dataset /`group`/`name` [nk][nj][ni], this rank's part from `local`.
  void field(const std::string& group, const std::string& name, const Hyperslab& part,
             const std::vector<double>& local, const std::string& units);
  /// The same for 8-bit integers (iblank).
  void field(const std::string& group, const std::string& name, const Hyperslab& part,
             const std::vector<std::int8_t>& local, const std::string& units);
  /// The same with any number of parts per rank (tiles; none included) of a dataset of `global` points.
  void fields(const std::string& group, const std::string& name, const std::array<int, 3>& global,
              const std::vector<Hyperslab>& parts, const std::vector<const std::vector<double>*>& locals,
              const std::string& units);
  void fields(const std::string& group, const std::string& name, const std::array<int, 3>& global,
              const std::vector<Hyperslab>& parts, const std::vector<const std::vector<std::int8_t>*>& locals,
              const std::string& units);
  /// A small 1-D dataset with the same values on every rank (rank 0 writes it).
  void vector(const std::string& group, const std::string& name, const std::vector<double>& values,
              const std::string& units);
  /// A string attribute of the group (created if needed).
  void attribute(const std::string& group, const std::string& name, const std::string& value);
  /// Closes the file and renames it to its real name (rank 0), then waits for every rank.
  void commit();

 private:
  long long group_id(const std::string& group);
  void close_all();
  std::string m_path, m_tmp;
  long long m_file = -1;
  std::vector<std::pair<std::string, long long>> m_groups;
  bool m_committed = false;
};

/// Reads a snapshot. The constructor is collective; it verifies the file (see the top of this file).
class SnapshotReader {
 public:
  explicit SnapshotReader(const std::string& path);
  ~SnapshotReader();
  SnapshotReader(const SnapshotReader&) = delete;
  SnapshotReader& operator=(const SnapshotReader&) = delete;

  const SnapshotInfo& info() const { return m_info; }
  const std::string& path() const { return m_path; }
  /// Whether /`group`/`name` exists.
  bool has(const std::string& group, const std::string& name) const;
  /// (ni, nj, nk) of a block-shaped dataset. Throws core::IoError when it is missing or not 3-D.
  std::array<int, 3> dims(const std::string& group, const std::string& name) const;
  /// This rank's part of a block-shaped dataset (collective).
  std::vector<double> field(const std::string& group, const std::string& name, const Hyperslab& part) const;
  /// Several parts of a dataset (tiles; none included), each in the order of field().
  std::vector<std::vector<double>> fields(const std::string& group, const std::string& name,
                                          const std::vector<Hyperslab>& parts) const;
  std::vector<std::int8_t> field_int8(const std::string& group, const std::string& name, const Hyperslab& part) const;
  /// A small 1-D dataset (every rank reads all of it).
  std::vector<double> vector(const std::string& group, const std::string& name) const;
  /// A string attribute of a group; "" when it is missing.
  std::string attribute(const std::string& group, const std::string& name) const;
  /// Names of the groups under /`group` (e.g. the blocks).
  std::vector<std::string> groups(const std::string& group) const;

 private:
  std::string m_path;
  long long m_file = -1;
  SnapshotInfo m_info;
};

/// Checks a snapshot on this process alone (serial driver): HDF5, the format attribute and version,
/// every dataset read in full (so its checksum is verified). Returns "" or what is wrong.
std::string verify_snapshot(const std::string& path);
/// The time of a verified snapshot (this process alone, no MPI); nothing when verify_snapshot finds a problem.
std::optional<double> snapshot_time(const std::string& path);

/// XDMF text that shows a snapshot's blocks in ParaView: coordinates, and every block-shaped dataset
/// of `fields` present for each block, as node attributes. `h5_name` is relative to the .xmf file.
struct XdmfBlock {
  std::string name;
  std::array<int, 3> dims{0, 0, 0};
  std::vector<std::string> scalars;                    ///< dataset names
  std::vector<std::pair<std::string, std::array<std::string, 3>>> vectors;  ///< name, components
};
std::string xdmf_snapshot(const std::string& h5_name, double time, const std::vector<XdmfBlock>& blocks);
/// A temporal collection over several snapshots' XDMF descriptions: (h5 name, time).
std::string xdmf_series(const std::vector<std::pair<std::string, double>>& snapshots, const std::vector<XdmfBlock>& blocks);

}  // namespace freeflight::io

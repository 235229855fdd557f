#include "freeflight/io/snapshot.hpp"

#include <fmt/format.h>
#include <hdf5.h>
#include <mpi.h>

#include <algorithm>
#include <optional>
#include <type_traits>
#include <cstdio>
#include <filesystem>

#include "freeflight/core/error.hpp"

namespace freeflight::io {
namespace {

constexpr const char* kFormat = "freeflight snapshot";

int rank() {
  int r = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &r);
  return r;
}

/// Whether every rank succeeded (collective).
bool all_ok(bool ok) {
  int mine = ok ? 0 : 1, any = 0;
  MPI_Allreduce(&mine, &any, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  return any == 0;
}

/// A file access list: MPI-IO over the world, or the serial driver; metadata in the 1.8+ format (its
/// object headers and superblock carry checksums).
hid_t access_list(bool parallel) {
  const hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
  if (parallel) H5Pset_fapl_mpio(fapl, MPI_COMM_WORLD, MPI_INFO_NULL);
  H5Pset_libver_bounds(fapl, H5F_LIBVER_V18, H5F_LIBVER_LATEST);
  return fapl;
}

void put_string(hid_t obj, const char* name, const std::string& value) {
  const hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, std::max<std::size_t>(value.size(), 1));
  const hid_t space = H5Screate(H5S_SCALAR);
  const hid_t attr = H5Acreate2(obj, name, type, space, H5P_DEFAULT, H5P_DEFAULT);
  const herr_t s = attr < 0 ? -1 : H5Awrite(attr, type, value.empty() ? "" : value.c_str());
  if (attr >= 0) H5Aclose(attr);
  H5Sclose(space);
  H5Tclose(type);
  if (s < 0) throw core::IoError(fmt::format("HDF5: cannot write the attribute '{}'", name));
}

template <class T>
void put_number(hid_t obj, const char* name, T value) {
  const hid_t type = std::is_integral_v<T> ? H5T_NATIVE_LLONG : H5T_NATIVE_DOUBLE;
  const hid_t file_type = std::is_integral_v<T> ? H5T_STD_I64LE : H5T_IEEE_F64LE;
  const hid_t space = H5Screate(H5S_SCALAR);
  const hid_t attr = H5Acreate2(obj, name, file_type, space, H5P_DEFAULT, H5P_DEFAULT);
  herr_t s = -1;
  if (attr >= 0) {
    if constexpr (std::is_integral_v<T>) {
      const long long v = value;
      s = H5Awrite(attr, type, &v);
    } else {
      const double v = value;
      s = H5Awrite(attr, type, &v);
    }
    H5Aclose(attr);
  }
  H5Sclose(space);
  if (s < 0) throw core::IoError(fmt::format("HDF5: cannot write the attribute '{}'", name));
}

/// A string attribute, or nothing when missing or not a string.
std::optional<std::string> get_string(hid_t obj, const char* name) {
  if (H5Aexists(obj, name) <= 0) return std::nullopt;
  const hid_t attr = H5Aopen(obj, name, H5P_DEFAULT);
  if (attr < 0) return std::nullopt;
  const hid_t type = H5Aget_type(attr);
  std::optional<std::string> out;
  if (H5Tget_class(type) == H5T_STRING && !H5Tis_variable_str(type)) {
    std::string buf(H5Tget_size(type), '\0');
    const hid_t mem = H5Tcopy(H5T_C_S1);
    H5Tset_size(mem, buf.size());
    if (H5Aread(attr, mem, buf.data()) >= 0) out = std::string(buf.c_str());
    H5Tclose(mem);
  }
  H5Tclose(type);
  H5Aclose(attr);
  return out;
}

std::optional<double> get_number(hid_t obj, const char* name) {
  if (H5Aexists(obj, name) <= 0) return std::nullopt;
  const hid_t attr = H5Aopen(obj, name, H5P_DEFAULT);
  if (attr < 0) return std::nullopt;
  double v = 0.0;
  const herr_t s = H5Aread(attr, H5T_NATIVE_DOUBLE, &v);
  H5Aclose(attr);
  if (s < 0) return std::nullopt;
  return v;
}

/// File and memory selections of a part (HDF5 order k, j, i).
struct Selection {
  hid_t file_space = -1, mem_space = -1;
  ~Selection() {
    if (file_space >= 0) H5Sclose(file_space);
    if (mem_space >= 0) H5Sclose(mem_space);
  }
};

void select(Selection& s, const Hyperslab& part) {
  const hsize_t dims[3] = {hsize_t(part.global[2]), hsize_t(part.global[1]), hsize_t(part.global[0])};
  const hsize_t start[3] = {hsize_t(part.begin[2]), hsize_t(part.begin[1]), hsize_t(part.begin[0])};
  const hsize_t count[3] = {hsize_t(part.count[2]), hsize_t(part.count[1]), hsize_t(part.count[0])};
  s.file_space = H5Screate_simple(3, dims, nullptr);
  s.mem_space = H5Screate_simple(3, count, nullptr);
  if (part.size() == 0) {
    H5Sselect_none(s.file_space);
    H5Sselect_none(s.mem_space);
  } else {
    H5Sselect_hyperslab(s.file_space, H5S_SELECT_SET, start, nullptr, count, nullptr);
  }
}

hid_t collective() {
  const hid_t dxpl = H5Pcreate(H5P_DATASET_XFER);
  H5Pset_dxpl_mpio(dxpl, H5FD_MPIO_COLLECTIVE);
  return dxpl;
}

/// What H5Ovisit finds: every dataset's path.
herr_t collect_datasets(hid_t, const char* name, const H5O_info_t* info, void* data) {
  if (info->type == H5O_TYPE_DATASET) static_cast<std::vector<std::string>*>(data)->push_back(name);
  return 0;
}

}  // namespace

// --- writer -------------------------------------------------------------------------------------

SnapshotWriter::SnapshotWriter(const std::string& path) : m_path(path), m_tmp(path + ".tmp") {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // errors become exceptions with our messages
  const hid_t fapl = access_list(true);
  m_file = H5Fcreate(m_tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl);
  H5Pclose(fapl);
  if (!all_ok(m_file >= 0)) {
    if (m_file >= 0) H5Fclose(m_file);
    m_file = -1;
    throw core::IoError(fmt::format("cannot create the snapshot '{}' (is the folder writable?)", m_tmp));
  }
}

namespace {
bool g_unclosed = false;
}  // namespace

bool unclosed_files() { return g_unclosed; }

void SnapshotWriter::close_all() {
  for (auto& [name, id] : m_groups) H5Gclose(id);
  m_groups.clear();
  // A file whose last blocks cannot reach the disk does not close; HDF5 would try again at
  // MPI_Finalize and crash there (H5F__close_cb): main ends such a process without it.
  if (m_file >= 0 && H5Fclose(m_file) < 0) g_unclosed = true;
  m_file = -1;
}

SnapshotWriter::~SnapshotWriter() {
  if (m_committed) return;
  close_all();
  if (rank() == 0) std::remove(m_tmp.c_str());
}

long long SnapshotWriter::group_id(const std::string& group) {
  if (group.empty() || group == "/") return m_file;
  for (const auto& [name, id] : m_groups)
    if (name == group) return id;
  // Parents first: "blocks/cavity" needs "blocks".
  const auto slash = group.rfind('/');
  if (slash != std::string::npos) group_id(group.substr(0, slash));
  const hid_t g = H5Gcreate2(m_file, group.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  if (g < 0) throw core::IoError(fmt::format("HDF5: cannot create the group '{}' in '{}'", group, m_tmp));
  m_groups.emplace_back(group, g);
  return g;
}

void SnapshotWriter::info(const SnapshotInfo& in) {
  const hid_t f = m_file;
  put_string(f, "format", kFormat);
  put_number(f, "format_version", static_cast<long long>(in.format_version));
  put_string(f, "code_version", in.code_version);
  put_string(f, "case_name", in.case_name);
  put_string(f, "case_type", in.case_type);
  put_string(f, "case_yaml", in.case_yaml);
  put_number(f, "step", static_cast<long long>(in.step));
  put_number(f, "time", in.time);
  put_number(f, "dt", in.dt);
  put_number(f, "cycle", in.cycle);
  put_string(f, "phase", in.phase);
  put_number(f, "time_levels", static_cast<long long>(in.time_levels));
  put_number(f, "ranks", static_cast<long long>(in.ranks));
}

/// The number of rounds of collective reads or writes when each rank has `parts` parts.
int rounds(std::size_t parts) {
  int n = static_cast<int>(parts);
  MPI_Allreduce(MPI_IN_PLACE, &n, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  return n;
}

/// Part m of `parts`, or an empty part of the same dataset.
Hyperslab part_or_none(const std::vector<Hyperslab>& parts, std::size_t m, const std::array<int, 3>& global) {
  if (m < parts.size()) return parts[m];
  Hyperslab none;
  none.global = global;
  return none;
}

template <class T>
static void write_field(hid_t group, const std::string& where, const std::string& name, const std::array<int, 3>& global,
                        const std::vector<Hyperslab>& parts, const std::vector<const std::vector<T>*>& locals,
                        const std::string& units) {
  for (std::size_t m = 0; m < parts.size(); ++m)
    if (locals[m]->size() != parts[m].size() || parts[m].global != global) {
      throw core::IoError(fmt::format("snapshot field {}/{}: {} values for a part of {} points (a bug)", where, name,
                                      locals[m]->size(), parts[m].size()));
    }
  const hid_t file_type = std::is_same_v<T, double> ? H5T_IEEE_F64LE : H5T_STD_I8LE;
  const hid_t mem_type = std::is_same_v<T, double> ? H5T_NATIVE_DOUBLE : H5T_NATIVE_SCHAR;
  // Chunks of whole i-lines and j-planes, up to 128 Ki values (1 MiB of doubles): few partial chunks.
  constexpr hsize_t kTarget = 131072;
  const hsize_t ci = std::min<hsize_t>(hsize_t(std::max(global[0], 1)), kTarget);
  const hsize_t cj = std::min<hsize_t>(hsize_t(std::max(global[1], 1)), std::max<hsize_t>(1, kTarget / ci));
  const hsize_t ck = std::min<hsize_t>(hsize_t(std::max(global[2], 1)), std::max<hsize_t>(1, kTarget / (ci * cj)));
  const hsize_t chunk[3] = {ck, cj, ci};
  const hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
  H5Pset_chunk(dcpl, 3, chunk);
  H5Pset_fletcher32(dcpl);
  const hid_t space = H5Screate_simple(
      3, std::array<hsize_t, 3>{hsize_t(global[2]), hsize_t(global[1]), hsize_t(global[0])}.data(), nullptr);
  const hid_t set = H5Dcreate2(group, name.c_str(), file_type, space, H5P_DEFAULT, dcpl, H5P_DEFAULT);
  H5Sclose(space);
  H5Pclose(dcpl);
  // Every verdict is agreed by all ranks (a full disk may fail one rank's part only): none goes on to
  // the next collective call while another has given up.
  if (!all_ok(set >= 0)) {
    if (set >= 0) H5Dclose(set);
    throw core::IoError(fmt::format("HDF5: cannot create the dataset {}/{} (is the disk full?)", where, name));
  }
  herr_t st = 0;
  const int n = rounds(parts.size());  // collective writes: every rank takes part in every round
  for (int m = 0; m < n; ++m) {
    const auto um = static_cast<std::size_t>(m);
    Selection s;
    select(s, part_or_none(parts, um, global));
    const hid_t dxpl = collective();
    static const std::vector<T> none(1);
    if (H5Dwrite(set, mem_type, s.mem_space, s.file_space, dxpl, (um < parts.size() ? locals[um] : &none)->data()) < 0)
      st = -1;
    H5Pclose(dxpl);
  }
  put_string(set, "units", units);
  H5Dclose(set);
  if (!all_ok(st >= 0)) throw core::IoError(fmt::format("HDF5: cannot write the dataset {}/{} (is the disk full?)", where, name));
}

template <class T>
static void write_field(hid_t group, const std::string& where, const std::string& name, const Hyperslab& part,
                        const std::vector<T>& local, const std::string& units) {
  write_field<T>(group, where, name, part.global, {part}, {&local}, units);
}

void SnapshotWriter::fields(const std::string& group, const std::string& name, const std::array<int, 3>& global,
                            const std::vector<Hyperslab>& parts, const std::vector<const std::vector<double>*>& locals,
                            const std::string& units) {
  write_field<double>(group_id(group), group, name, global, parts, locals, units);
}

void SnapshotWriter::fields(const std::string& group, const std::string& name, const std::array<int, 3>& global,
                            const std::vector<Hyperslab>& parts,
                            const std::vector<const std::vector<std::int8_t>*>& locals, const std::string& units) {
  write_field<std::int8_t>(group_id(group), group, name, global, parts, locals, units);
}

void SnapshotWriter::field(const std::string& group, const std::string& name, const Hyperslab& part,
                           const std::vector<double>& local, const std::string& units) {
  write_field(group_id(group), group, name, part, local, units);
}

void SnapshotWriter::field(const std::string& group, const std::string& name, const Hyperslab& part,
                           const std::vector<std::int8_t>& local, const std::string& units) {
  write_field(group_id(group), group, name, part, local, units);
}

void SnapshotWriter::vector(const std::string& group, const std::string& name, const std::vector<double>& values,
                            const std::string& units) {
  const hid_t g = group_id(group);
  const hsize_t n = std::max<hsize_t>(values.size(), 1);
  const hid_t space = H5Screate_simple(1, &n, nullptr);
  const hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
  H5Pset_chunk(dcpl, 1, &n);
  H5Pset_fletcher32(dcpl);
  const hid_t set = H5Dcreate2(g, name.c_str(), H5T_IEEE_F64LE, space, H5P_DEFAULT, dcpl, H5P_DEFAULT);
  H5Pclose(dcpl);
  herr_t st = -1;
  if (set >= 0) {
    const hid_t mem = H5Screate_simple(1, &n, nullptr);
    const hid_t file_space = H5Scopy(space);
    std::vector<double> data = values;
    data.resize(n, 0.0);
    if (rank() != 0) {
      H5Sselect_none(mem);
      H5Sselect_none(file_space);
    }
    const hid_t dxpl = collective();
    st = H5Dwrite(set, H5T_NATIVE_DOUBLE, mem, file_space, dxpl, data.data());
    H5Pclose(dxpl);
    H5Sclose(file_space);
    H5Sclose(mem);
    put_string(set, "units", units);
    H5Dclose(set);
  }
  H5Sclose(space);
  if (!all_ok(st >= 0)) throw core::IoError(fmt::format("HDF5: cannot write the dataset {}/{} (is the disk full?)", group, name));
}

void SnapshotWriter::attribute(const std::string& group, const std::string& name, const std::string& value) {
  put_string(group_id(group), name.c_str(), value);
}

void SnapshotWriter::commit() {
  close_all();
  MPI_Barrier(MPI_COMM_WORLD);
  bool ok = true;
  if (rank() == 0) ok = std::rename(m_tmp.c_str(), m_path.c_str()) == 0;
  if (!all_ok(ok)) {
    if (rank() == 0) std::remove(m_tmp.c_str());
    m_committed = true;
    throw core::IoError(fmt::format("cannot rename the snapshot '{}' to '{}'", m_tmp, m_path));
  }
  m_committed = true;
}

// --- reader -------------------------------------------------------------------------------------

std::optional<double> snapshot_time(const std::string& path) {
  if (!verify_snapshot(path).empty()) return std::nullopt;
  const hid_t fapl = access_list(false);
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, fapl);
  H5Pclose(fapl);
  if (file < 0) return std::nullopt;
  const auto t = get_number(file, "time");
  H5Fclose(file);
  return t;
}

std::string verify_snapshot(const std::string& path) {
  namespace fs = std::filesystem;
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  std::error_code ec;
  if (!fs::exists(path, ec)) return "no such file";
  if (!fs::is_regular_file(path, ec)) return "not a regular file (a snapshot is an HDF5 file)";
  if (fs::file_size(path, ec) == 0) return "the file is empty";
  if (H5Fis_hdf5(path.c_str()) <= 0) return "not an HDF5 file (or its superblock is damaged)";
  const hid_t fapl = access_list(false);
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, fapl);
  H5Pclose(fapl);
  if (file < 0) return "HDF5 cannot open it: the file is truncated or damaged";
  std::string problem;
  const auto format = get_string(file, "format");
  const auto version = get_number(file, "format_version");
  if (!format || *format != kFormat) {
    problem = "an HDF5 file, but not a freeflight snapshot (no 'format = freeflight snapshot' attribute)";
  } else if (!version || static_cast<int>(*version) != kSnapshotFormatVersion) {
    problem = fmt::format("snapshot format version {} (this freeflight reads version {})",
                          version ? fmt::format("{}", *version) : "?", kSnapshotFormatVersion);
  } else {
    for (const char* key : {"code_version", "case_yaml", "case_type", "phase"})
      if (!get_string(file, key)) problem = fmt::format("the attribute '{}' is missing or damaged", key);
    for (const char* key : {"step", "time", "dt", "cycle", "time_levels", "ranks"})
      if (!get_number(file, key)) problem = fmt::format("the attribute '{}' is missing or damaged", key);
  }
  if (problem.empty()) {
    std::vector<std::string> sets;
    if (H5Ovisit(file, H5_INDEX_NAME, H5_ITER_NATIVE, collect_datasets, &sets) < 0) {
      problem = "its group structure cannot be read (damaged)";
    }
    for (const auto& name : sets) {
      if (!problem.empty()) break;
      const hid_t set = H5Dopen2(file, name.c_str(), H5P_DEFAULT);
      if (set < 0) {
        problem = fmt::format("the dataset '{}' cannot be opened (damaged)", name);
        break;
      }
      const hid_t type = H5Dget_type(set), space = H5Dget_space(set);
      const hssize_t n = H5Sget_simple_extent_npoints(space);
      const std::size_t size = H5Tget_size(type);
      if (n < 0 || size == 0) {
        problem = fmt::format("the dataset '{}' has a damaged header", name);
      } else {
        std::vector<unsigned char> buf(static_cast<std::size_t>(n) * size);
        if (H5Dread(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data()) < 0) {
          problem = fmt::format("the dataset '{}' fails its checksum or cannot be read (the file is damaged)", name);
        }
      }
      H5Sclose(space);
      H5Tclose(type);
      H5Dclose(set);
    }
  }
  if (H5Fclose(file) < 0 && problem.empty()) problem = "HDF5 cannot close it (damaged)";
  return problem;
}

SnapshotReader::SnapshotReader(const std::string& path) : m_path(path) {
  // Verified on rank 0 alone, so that every rank agrees on the verdict before anything is read.
  std::string problem = rank() == 0 ? verify_snapshot(path) : std::string();
  int len = static_cast<int>(problem.size());
  MPI_Bcast(&len, 1, MPI_INT, 0, MPI_COMM_WORLD);
  problem.resize(static_cast<std::size_t>(len));
  MPI_Bcast(problem.data(), len, MPI_CHAR, 0, MPI_COMM_WORLD);
  if (!problem.empty()) throw core::IoError(fmt::format("--restart {}: {}", path, problem));
  const hid_t fapl = access_list(true);
  m_file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, fapl);
  H5Pclose(fapl);
  if (!all_ok(m_file >= 0)) {
    if (m_file >= 0) H5Fclose(m_file);
    m_file = -1;
    throw core::IoError(fmt::format("--restart {}: HDF5 cannot open it on every rank", path));
  }
  m_info.format_version = static_cast<int>(*get_number(m_file, "format_version"));
  m_info.code_version = *get_string(m_file, "code_version");
  m_info.case_name = get_string(m_file, "case_name").value_or("");
  m_info.case_type = *get_string(m_file, "case_type");
  m_info.case_yaml = *get_string(m_file, "case_yaml");
  m_info.step = static_cast<std::int64_t>(*get_number(m_file, "step"));
  m_info.time = *get_number(m_file, "time");
  m_info.dt = *get_number(m_file, "dt");
  m_info.cycle = *get_number(m_file, "cycle");
  m_info.phase = *get_string(m_file, "phase");
  m_info.time_levels = static_cast<int>(*get_number(m_file, "time_levels"));
  m_info.ranks = static_cast<int>(*get_number(m_file, "ranks"));
}

SnapshotReader::~SnapshotReader() {
  if (m_file >= 0) H5Fclose(m_file);
}

bool SnapshotReader::has(const std::string& group, const std::string& name) const {
  const std::string p = group + "/" + name;
  // Each level must exist before the next can be asked about.
  std::string prefix;
  std::size_t pos = 0;
  while (pos != std::string::npos) {
    const auto next = p.find('/', pos);
    prefix = p.substr(0, next);
    if (!prefix.empty() && H5Lexists(m_file, prefix.c_str(), H5P_DEFAULT) <= 0) return false;
    pos = next == std::string::npos ? next : next + 1;
  }
  return true;
}

std::array<int, 3> SnapshotReader::dims(const std::string& group, const std::string& name) const {
  if (!has(group, name)) throw core::IoError(fmt::format("--restart {}: no dataset {}/{}", m_path, group, name));
  const hid_t set = H5Dopen2(m_file, (group + "/" + name).c_str(), H5P_DEFAULT);
  const hid_t space = H5Dget_space(set);
  hsize_t d[3] = {0, 0, 0};
  const int rank_ = H5Sget_simple_extent_ndims(space);
  if (rank_ == 3) H5Sget_simple_extent_dims(space, d, nullptr);
  H5Sclose(space);
  H5Dclose(set);
  if (rank_ != 3) throw core::IoError(fmt::format("--restart {}: {}/{} is not a 3-D dataset", m_path, group, name));
  return {int(d[2]), int(d[1]), int(d[0])};
}

template <class T>
static std::vector<std::vector<T>> read_fields(hid_t file, const std::string& path, const std::string& where,
                                               const std::vector<Hyperslab>& parts) {
  std::vector<std::vector<T>> out;
  for (const auto& p : parts) out.emplace_back(p.size());
  const hid_t set = H5Dopen2(file, where.c_str(), H5P_DEFAULT);
  herr_t st = set >= 0 ? 0 : -1;
  std::array<int, 3> global{0, 0, 0};
  if (set >= 0) {
    const hid_t space = H5Dget_space(set);
    hsize_t dims[3] = {0, 0, 0};
    if (H5Sget_simple_extent_ndims(space) == 3) H5Sget_simple_extent_dims(space, dims, nullptr);
    H5Sclose(space);
    global = {int(dims[2]), int(dims[1]), int(dims[0])};
  }
  const int n = rounds(parts.size());
  for (int m = 0; m < n && set >= 0; ++m) {
    const auto um = static_cast<std::size_t>(m);
    Selection s;
    select(s, part_or_none(parts, um, um < parts.size() ? parts[um].global : global));
    const hid_t dxpl = collective();
    static std::vector<T> none(1);
    if (H5Dread(set, std::is_same_v<T, double> ? H5T_NATIVE_DOUBLE : H5T_NATIVE_SCHAR, s.mem_space, s.file_space, dxpl,
                um < parts.size() ? out[um].data() : none.data()) < 0)
      st = -1;
    H5Pclose(dxpl);
  }
  if (set >= 0) H5Dclose(set);
  if (!all_ok(st >= 0)) throw core::IoError(fmt::format("--restart {}: cannot read {}", path, where));
  return out;
}

template <class T>
static std::vector<T> read_field(hid_t file, const std::string& path, const std::string& where, const Hyperslab& part) {
  return std::move(read_fields<T>(file, path, where, {part})[0]);
}

std::vector<std::vector<double>> SnapshotReader::fields(const std::string& group, const std::string& name,
                                                        const std::vector<Hyperslab>& parts) const {
  return read_fields<double>(m_file, m_path, group + "/" + name, parts);
}

std::vector<double> SnapshotReader::field(const std::string& group, const std::string& name, const Hyperslab& part) const {
  return read_field<double>(m_file, m_path, group + "/" + name, part);
}

std::vector<std::int8_t> SnapshotReader::field_int8(const std::string& group, const std::string& name,
                                                    const Hyperslab& part) const {
  return read_field<std::int8_t>(m_file, m_path, group + "/" + name, part);
}

std::vector<double> SnapshotReader::vector(const std::string& group, const std::string& name) const {
  if (!has(group, name)) throw core::IoError(fmt::format("--restart {}: no dataset {}/{}", m_path, group, name));
  const hid_t set = H5Dopen2(m_file, (group + "/" + name).c_str(), H5P_DEFAULT);
  const hid_t space = H5Dget_space(set);
  std::vector<double> out(static_cast<std::size_t>(std::max<hssize_t>(H5Sget_simple_extent_npoints(space), 0)));
  H5Sclose(space);
  const herr_t st = H5Dread(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data());
  H5Dclose(set);
  if (!all_ok(st >= 0)) throw core::IoError(fmt::format("--restart {}: cannot read {}/{}", m_path, group, name));
  return out;
}

std::string SnapshotReader::attribute(const std::string& group, const std::string& name) const {
  const hid_t g = H5Oopen(m_file, group.empty() ? "/" : group.c_str(), H5P_DEFAULT);
  if (g < 0) return "";
  const auto v = get_string(g, name.c_str());
  H5Oclose(g);
  return v.value_or("");
}

std::vector<std::string> SnapshotReader::groups(const std::string& group) const {
  std::vector<std::string> out;
  if (H5Lexists(m_file, group.c_str(), H5P_DEFAULT) <= 0) return out;
  const hid_t g = H5Gopen2(m_file, group.c_str(), H5P_DEFAULT);
  H5G_info_t info;
  H5Gget_info(g, &info);
  for (hsize_t i = 0; i < info.nlinks; ++i) {
    const ssize_t len = H5Lget_name_by_idx(g, ".", H5_INDEX_CRT_ORDER, H5_ITER_INC, i, nullptr, 0, H5P_DEFAULT);
    if (len < 0) {
      // Creation order is not tracked by default; fall back to names.
      const ssize_t l2 = H5Lget_name_by_idx(g, ".", H5_INDEX_NAME, H5_ITER_INC, i, nullptr, 0, H5P_DEFAULT);
      std::string name(static_cast<std::size_t>(std::max<ssize_t>(l2, 0)) + 1, '\0');
      H5Lget_name_by_idx(g, ".", H5_INDEX_NAME, H5_ITER_INC, i, name.data(), name.size(), H5P_DEFAULT);
      out.emplace_back(name.c_str());
      continue;
    }
    std::string name(static_cast<std::size_t>(len) + 1, '\0');
    H5Lget_name_by_idx(g, ".", H5_INDEX_CRT_ORDER, H5_ITER_INC, i, name.data(), name.size(), H5P_DEFAULT);
    out.emplace_back(name.c_str());
  }
  H5Gclose(g);
  return out;
}

// --- XDMF ---------------------------------------------------------------------------------------

namespace {
std::string xdmf_grid(const std::string& h5, const XdmfBlock& b, const std::string& indent) {
  const std::string dims = fmt::format("{} {} {}", b.dims[2], b.dims[1], b.dims[0]);
  auto item = [&](const std::string& set, int precision) {
    return fmt::format("<DataItem Dimensions=\"{}\" NumberType=\"{}\" Precision=\"{}\" Format=\"HDF\">{}:/blocks/{}/{}"
                       "</DataItem>",
                       dims, precision == 1 ? "Char" : "Float", precision, h5, b.name, set);
  };
  std::string x = fmt::format("{}<Grid Name=\"{}\" GridType=\"Uniform\">\n", indent, b.name);
  x += fmt::format("{} <Topology TopologyType=\"3DSMesh\" Dimensions=\"{}\"/>\n", indent, dims);
  x += fmt::format("{} <Geometry GeometryType=\"X_Y_Z\">\n", indent);
  for (const char* c : {"x", "y", "z"}) x += fmt::format("{}  {}\n", indent, item(c, 8));
  x += fmt::format("{} </Geometry>\n", indent);
  for (const auto& s : b.scalars) {
    x += fmt::format("{} <Attribute Name=\"{}\" AttributeType=\"Scalar\" Center=\"Node\">\n{}  {}\n{} </Attribute>\n",
                     indent, s, indent, item(s, s == "iblank" ? 1 : 8), indent);
  }
  for (const auto& [name, comps] : b.vectors) {
    x += fmt::format("{} <Attribute Name=\"{}\" AttributeType=\"Vector\" Center=\"Node\">\n", indent, name);
    x += fmt::format("{}  <DataItem ItemType=\"Function\" Function=\"JOIN($0, $1, $2)\" Dimensions=\"{} 3\">\n", indent,
                     dims);
    for (const auto& c : comps) x += fmt::format("{}   {}\n", indent, item(c, 8));
    x += fmt::format("{}  </DataItem>\n{} </Attribute>\n", indent, indent);
  }
  x += fmt::format("{}</Grid>\n", indent);
  return x;
}
}  // namespace

std::string xdmf_snapshot(const std::string& h5_name, double time, const std::vector<XdmfBlock>& blocks) {
  std::string x = "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n <Domain>\n"
                  "  <Grid Name=\"snapshot\" GridType=\"Collection\" CollectionType=\"Spatial\">\n";
  x += fmt::format("   <Time Value=\"{:.17g}\"/>\n", time);
  for (const auto& b : blocks) x += xdmf_grid(h5_name, b, "   ");
  x += "  </Grid>\n </Domain>\n</Xdmf>\n";
  return x;
}

std::string xdmf_series(const std::vector<std::pair<std::string, double>>& snapshots,
                        const std::vector<XdmfBlock>& blocks) {
  std::string x = "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n <Domain>\n"
                  "  <Grid Name=\"series\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (const auto& [h5, t] : snapshots) {
    x += "   <Grid Name=\"snapshot\" GridType=\"Collection\" CollectionType=\"Spatial\">\n";
    x += fmt::format("    <Time Value=\"{:.17g}\"/>\n", t);
    for (const auto& b : blocks) x += xdmf_grid(h5, b, "    ");
    x += "   </Grid>\n";
  }
  x += "  </Grid>\n </Domain>\n</Xdmf>\n";
  return x;
}

}  // namespace freeflight::io

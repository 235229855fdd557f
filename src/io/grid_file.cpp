#include "freeflight/io/grid_file.hpp"

#include <fmt/format.h>
#include <hdf5.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>

#include "freeflight/core/error.hpp"
#include "freeflight/core/files.hpp"

namespace freeflight::io {
namespace {

using grid::real_points;

void check(herr_t status, const std::string& what) {
  if (status < 0) throw core::IoError(fmt::format("HDF5: cannot {}", what));
}

void write_string_attribute(hid_t obj, const char* name, const std::string& value) {
  const hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, value.size() + 1);
  const hid_t space = H5Screate(H5S_SCALAR);
  const hid_t attr = H5Acreate2(obj, name, type, space, H5P_DEFAULT, H5P_DEFAULT);
  const herr_t s = H5Awrite(attr, type, value.c_str());
  H5Aclose(attr);
  H5Sclose(space);
  H5Tclose(type);
  check(s, fmt::format("write attribute {}", name));
}

void write_dataset(hid_t group, const std::string& name, const grid::Block& b, const std::vector<double>& data,
                   const char* units) {
  const hsize_t dims[3] = {static_cast<hsize_t>(b.dims().nk), static_cast<hsize_t>(b.dims().nj),
                           static_cast<hsize_t>(b.dims().ni)};
  const hid_t space = H5Screate_simple(3, dims, nullptr);
  const hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
  H5Pset_chunk(dcpl, 3, dims);
  H5Pset_fletcher32(dcpl);
  const hid_t set = H5Dcreate2(group, name.c_str(), H5T_IEEE_F64LE, space, H5P_DEFAULT, dcpl, H5P_DEFAULT);
  const herr_t s = set < 0 ? -1 : H5Dwrite(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data());
  if (set >= 0) {
    write_string_attribute(set, "units", units);
    H5Dclose(set);
  }
  H5Pclose(dcpl);
  H5Sclose(space);
  check(s, fmt::format("write dataset {}/{}", b.name(), name));
}

std::string xdmf(const std::string& h5_name, const std::vector<grid::Block>& blocks) {
  std::string x = "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n <Domain>\n"
                  "  <Grid Name=\"blocks\" GridType=\"Collection\" CollectionType=\"Spatial\">\n";
  for (const auto& b : blocks) {
    const std::string dims = fmt::format("{} {} {}", b.dims().nk, b.dims().nj, b.dims().ni);
    auto item = [&](const std::string& set) {
      return fmt::format("<DataItem Dimensions=\"{}\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">{}:/{}/{}"
                         "</DataItem>",
                         dims, h5_name, b.name(), set);
    };
    x += fmt::format("   <Grid Name=\"{}\" GridType=\"Uniform\">\n", b.name());
    x += fmt::format("    <Topology TopologyType=\"3DSMesh\" Dimensions=\"{}\"/>\n", dims);
    x += "    <Geometry GeometryType=\"X_Y_Z\">\n";
    for (const char* c : {"x", "y", "z"}) x += "     " + item(c) + "\n";
    x += "    </Geometry>\n";
    x += "    <Attribute Name=\"volume\" AttributeType=\"Scalar\" Center=\"Node\">\n     " + item("volume") +
         "\n    </Attribute>\n";
    x += "   </Grid>\n";
  }
  x += "  </Grid>\n </Domain>\n</Xdmf>\n";
  return x;
}

}  // namespace

void write_grid_files(const std::string& dir, const std::string& stem, const std::vector<grid::Block>& blocks) {
  namespace fs = std::filesystem;
  const std::string h5 = (fs::path(dir) / (stem + ".h5")).string();
  const std::string tmp = fmt::format("{}.tmp.{}", h5, static_cast<long>(::getpid()));
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // errors become exceptions with our messages
  const hid_t file = H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (file < 0) throw core::IoError(fmt::format("cannot create '{}'", tmp));
  try {
    write_string_attribute(file, "format", "freeflight grid 1");
    write_string_attribute(file, "units", "lengths in reference lengths L_ref; volume = 1/J in L_ref^3");
    for (const auto& b : blocks) {
      const hid_t g = H5Gcreate2(file, b.name().c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
      if (g < 0) throw core::IoError(fmt::format("HDF5: cannot create group {}", b.name()));
      write_dataset(g, "x", b, real_points(b, b.x()), "L_ref");
      write_dataset(g, "y", b, real_points(b, b.y()), "L_ref");
      write_dataset(g, "z", b, real_points(b, b.z()), "L_ref");
      write_dataset(g, "volume", b, real_points(b, b.metrics().volume), "L_ref^3");
      const char* names[3] = {"s_xi", "s_eta", "s_zeta"};
      const std::array s{&b.metrics().s_xi, &b.metrics().s_eta, &b.metrics().s_zeta};
      for (int d = 0; d < 3; ++d)
        for (int c = 0; c < 3; ++c) {
          write_dataset(g, fmt::format("{}_{}", names[d], "xyz"[c]), b, real_points(b, (*s[d])[c]), "L_ref^2");
        }
      H5Gclose(g);
    }
  } catch (...) {
    H5Fclose(file);
    std::remove(tmp.c_str());
    throw;
  }
  if (H5Fclose(file) < 0) {
    std::remove(tmp.c_str());
    throw core::IoError(fmt::format("cannot close '{}'", tmp));
  }
  if (std::rename(tmp.c_str(), h5.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw core::IoError(fmt::format("cannot move '{}' to '{}'", tmp, h5));
  }
  core::write_file_atomically((fs::path(dir) / (stem + ".xmf")).string(), xdmf(stem + ".h5", blocks));
}

}  // namespace freeflight::io

#include "rths/runtime/signal_files.h"

#include <fmt/format.h>
#include <hdf5.h>

#include <cstdio>
#include <filesystem>
#include <stdexcept>

namespace rths::runtime {
namespace {

void Check(herr_t status, const std::string& what) {
  if (status < 0) throw std::runtime_error(what);
}

void WriteStringAttribute(hid_t obj, const char* name, const std::string& value) {
  hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, value.empty() ? 1 : value.size());
  H5Tset_strpad(type, H5T_STR_NULLTERM);
  hid_t space = H5Screate(H5S_SCALAR);
  hid_t attr = H5Acreate2(obj, name, type, space, H5P_DEFAULT, H5P_DEFAULT);
  herr_t st = H5Awrite(attr, type, value.empty() ? "" : value.c_str());
  H5Aclose(attr);
  H5Sclose(space);
  H5Tclose(type);
  Check(st, std::string("cannot write attribute ") + name);
}

void WriteDoubleAttribute(hid_t obj, const char* name, double value) {
  hid_t space = H5Screate(H5S_SCALAR);
  hid_t attr = H5Acreate2(obj, name, H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, H5P_DEFAULT);
  herr_t st = H5Awrite(attr, H5T_NATIVE_DOUBLE, &value);
  H5Aclose(attr);
  H5Sclose(space);
  Check(st, std::string("cannot write attribute ") + name);
}

// One group of 1-D float64 datasets, one per channel, with `unit` and `description`.
void WriteGroup(hid_t file, const std::string& path, const std::string& name, const Recording& rec) {
  hid_t group = H5Gcreate2(file, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  if (group < 0) throw std::runtime_error(fmt::format("{}: cannot create /{}", path, name));
  const hsize_t n = rec.size();
  for (std::size_t c = 0; c < rec.channel_count(); ++c) {
    const int ch = static_cast<int>(c);
    hid_t space = H5Screate_simple(1, &n, nullptr);
    // Contiguous and uncompressed: deflate cost 20× the whole computation of a benchmark run
    // (bench/peer_c_loop_bench, BM_Hdf5Layout) for a 20 % smaller file.
    hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
    hid_t ds = H5Dcreate2(group, rec.name(ch).c_str(), H5T_NATIVE_DOUBLE, space, H5P_DEFAULT,
                          dcpl, H5P_DEFAULT);
    herr_t st = ds < 0 ? -1
                       : (n ? H5Dwrite(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT,
                                       rec.data(ch).data())
                            : 0);
    if (ds >= 0) {
      WriteStringAttribute(ds, "unit", rec.unit(ch));
      WriteStringAttribute(ds, "description", rec.description(ch));
      H5Dclose(ds);
    }
    H5Pclose(dcpl);
    H5Sclose(space);
    if (st < 0) H5Gclose(group);
    Check(st, fmt::format("{}: cannot write dataset /{}/{}", path, name, rec.name(ch)));
  }
  H5Gclose(group);
}

}  // namespace

void RemoveOldRunFile(const std::string& path) noexcept {
  std::error_code ec;
  if (std::filesystem::symlink_status(path, ec).type() == std::filesystem::file_type::regular)
    std::filesystem::remove(path, ec);
}

void WriteSignalsHdf5(const std::string& path, const Recording& rec, const SignalFileInfo& info) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  RemoveOldRunFile(path);
  hid_t file = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (file < 0) throw std::runtime_error(fmt::format("{}: cannot create the HDF5 file", path));
  try {
    WriteStringAttribute(file, "scenario", info.scenario);
    WriteDoubleAttribute(file, "rate_hz", info.rate_hz);
    WriteStringAttribute(file, "rths_version", RTHS_VERSION);
    for (const auto& [k, v] : info.attributes) WriteStringAttribute(file, k.c_str(), v);
    WriteGroup(file, path, "signals", rec);
    for (const auto& [name, r] : info.groups)
      if (r) WriteGroup(file, path, name, *r);
  } catch (...) {
    H5Fclose(file);
    throw;
  }
  if (H5Fclose(file) < 0) throw std::runtime_error(fmt::format("{}: cannot close the HDF5 file", path));
}

void WriteSignalsCsv(const std::string& path, const Recording& rec) {
  RemoveOldRunFile(path);
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) throw std::runtime_error(fmt::format("{}: cannot create the CSV file", path));
  for (std::size_t c = 0; c < rec.channel_count(); ++c) {
    const int ch = static_cast<int>(c);
    std::fprintf(f, "%s%s [%s]", c ? "," : "", rec.name(ch).c_str(), rec.unit(ch).c_str());
  }
  std::fputc('\n', f);
  for (std::size_t k = 0; k < rec.size(); ++k) {
    for (std::size_t c = 0; c < rec.channel_count(); ++c)
      std::fprintf(f, "%s%.17g", c ? "," : "", rec.data(static_cast<int>(c))[k]);
    std::fputc('\n', f);
  }
  if (std::fclose(f) != 0) throw std::runtime_error(fmt::format("{}: error writing the CSV file", path));
}

std::map<std::string, std::vector<double>> ReadSignalsHdf5(const std::string& path) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (file < 0) throw std::runtime_error(fmt::format("{}: cannot open as HDF5", path));
  std::map<std::string, std::vector<double>> out;
  hid_t group = H5Gopen2(file, "signals", H5P_DEFAULT);
  if (group < 0) {
    H5Fclose(file);
    throw std::runtime_error(fmt::format("{}: no /signals group (not an rths signals file)", path));
  }
  H5G_info_t gi;
  H5Gget_info(group, &gi);
  for (hsize_t i = 0; i < gi.nlinks; ++i) {
    char name[256];
    H5Lget_name_by_idx(group, ".", H5_INDEX_NAME, H5_ITER_INC, i, name, sizeof name, H5P_DEFAULT);
    hid_t ds = H5Dopen2(group, name, H5P_DEFAULT);
    if (ds < 0) continue;
    hid_t space = H5Dget_space(ds);
    if (H5Sget_simple_extent_ndims(space) != 1) {  // not an rths channel
      H5Sclose(space);
      H5Dclose(ds);
      continue;
    }
    hsize_t n = 0;
    H5Sget_simple_extent_dims(space, &n, nullptr);
    std::vector<double> v(n);
    if (n) H5Dread(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
    out[name] = std::move(v);
    H5Sclose(space);
    H5Dclose(ds);
  }
  H5Gclose(group);
  H5Fclose(file);
  return out;
}

}  // namespace rths::runtime

#include "rths/matlab/mat_file.h"

#include <fmt/format.h>
#include <hdf5.h>
#include <matio.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "rths/core/error.h"

namespace rths::matlab {
namespace fs = std::filesystem;
namespace {

const char* ClassName(matvar_t* v) {
  if (v->isLogical) return "logical";
  switch (v->class_type) {
    case MAT_C_EMPTY: return "empty";
    case MAT_C_CELL: return "cell";
    case MAT_C_STRUCT: return "struct";
    case MAT_C_OBJECT: return "object";
    case MAT_C_CHAR: return "char";
    case MAT_C_SPARSE: return "sparse";
    case MAT_C_DOUBLE: return "double";
    case MAT_C_SINGLE: return "single";
    case MAT_C_INT8: return "int8";
    case MAT_C_UINT8: return "uint8";
    case MAT_C_INT16: return "int16";
    case MAT_C_UINT16: return "uint16";
    case MAT_C_INT32: return "int32";
    case MAT_C_UINT32: return "uint32";
    case MAT_C_INT64: return "int64";
    case MAT_C_UINT64: return "uint64";
    case MAT_C_FUNCTION: return "function";
    default: return "unknown";
  }
}

std::string SizeText(matvar_t* v) {
  std::string s;
  for (int d = 0; d < v->rank; ++d) {
    if (d) s += 'x';
    s += std::to_string(v->dims[d]);
  }
  return s.empty() ? "0x0" : s;
}

bool IsNumericClass(matio_classes c) {
  switch (c) {
    case MAT_C_DOUBLE: case MAT_C_SINGLE: case MAT_C_INT8: case MAT_C_UINT8: case MAT_C_INT16:
    case MAT_C_UINT16: case MAT_C_INT32: case MAT_C_UINT32: case MAT_C_INT64: case MAT_C_UINT64:
      return true;
    default:
      return false;
  }
}

template <typename T>
void Convert(const void* p, std::size_t n, std::vector<double>& out) {
  const T* d = static_cast<const T*>(p);
  out.resize(n);
  for (std::size_t i = 0; i < n; ++i) out[i] = static_cast<double>(d[i]);
}

constexpr const char* kReserved[] = {"t", "units", "descriptions", "channels", "summary", "realtime",
                                     "rths_version", "scenario", "rate_hz"};

// --- writing helpers ---------------------------------------------------------------------------

matvar_t* DoubleVar(const char* name, std::size_t rows, std::size_t cols, const double* data) {
  size_t dims[2] = {rows, cols};
  return Mat_VarCreate(name, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, const_cast<double*>(data), 0);
}

matvar_t* CharVar(const char* name, const std::string& s) {
  size_t dims[2] = {s.empty() ? 0u : 1u, s.size()};
  return Mat_VarCreate(name, MAT_C_CHAR, MAT_T_UINT8, 2, dims, s.empty() ? nullptr : const_cast<char*>(s.data()), 0);
}

matvar_t* JsonVar(const char* name, const nlohmann::json& j);

matvar_t* StructVar(const char* name, const std::vector<std::pair<std::string, matvar_t*>>& fields) {
  std::vector<const char*> names;
  for (const auto& f : fields) names.push_back(f.first.c_str());
  size_t dims[2] = {1, 1};
  matvar_t* s = Mat_VarCreateStruct(name, 2, dims, names.empty() ? nullptr : names.data(),
                                    static_cast<unsigned>(names.size()));
  if (!s) throw std::runtime_error(fmt::format("cannot create the MATLAB struct {}", name ? name : "(field)"));
  for (const auto& [f, v] : fields) Mat_VarSetStructFieldByName(s, f.c_str(), 0, v);
  return s;
}

matvar_t* JsonVar(const char* name, const nlohmann::json& j) {
  if (j.is_object()) {
    std::set<std::string> taken;
    std::vector<std::pair<std::string, matvar_t*>> fields;
    for (const auto& [k, v] : j.items()) {
      std::string n = MatlabName(k, &taken);
      fields.emplace_back(n, JsonVar(nullptr, v));
    }
    return StructVar(name, fields);
  }
  if (j.is_number()) {
    const double v = j.get<double>();
    return DoubleVar(name, 1, 1, &v);
  }
  if (j.is_boolean()) {
    std::uint8_t b = j.get<bool>() ? 1 : 0;
    size_t dims[2] = {1, 1};
    return Mat_VarCreate(name, MAT_C_UINT8, MAT_T_UINT8, 2, dims, &b, MAT_F_LOGICAL);
  }
  if (j.is_string()) return CharVar(name, j.get<std::string>());
  if (j.is_null()) return DoubleVar(name, 0, 0, nullptr);
  // Arrays: all numbers → a 1×n double row; otherwise a 1×n cell.
  bool numbers = !j.empty();
  for (const auto& e : j) numbers = numbers && e.is_number();
  if (numbers || j.empty()) {
    std::vector<double> v;
    for (const auto& e : j) v.push_back(e.get<double>());
    return DoubleVar(name, j.empty() ? 0 : 1, v.size(), v.empty() ? nullptr : v.data());
  }
  size_t dims[2] = {1, j.size()};
  matvar_t* c = Mat_VarCreate(name, MAT_C_CELL, MAT_T_CELL, 2, dims, nullptr, 0);
  for (std::size_t i = 0; i < j.size(); ++i) Mat_VarSetCell(c, static_cast<int>(i), JsonVar(nullptr, j[i]));
  return c;
}

// --- HDF5 --------------------------------------------------------------------------------------

std::string ReadStringAttribute(hid_t obj, const char* name) {
  if (H5Aexists(obj, name) <= 0) return "";
  hid_t a = H5Aopen(obj, name, H5P_DEFAULT);
  hid_t type = H5Aget_type(a);
  std::string out;
  if (H5Tget_class(type) == H5T_STRING) {
    if (H5Tis_variable_str(type) > 0) {
      char* s = nullptr;
      hid_t mt = H5Tcopy(H5T_C_S1);
      H5Tset_size(mt, H5T_VARIABLE);
      if (H5Aread(a, mt, &s) >= 0 && s) out = s;
      if (s) H5free_memory(s);
      H5Tclose(mt);
    } else {
      std::size_t n = H5Tget_size(type);
      std::string buf(n, '\0');
      if (H5Aread(a, type, buf.data()) >= 0) out = buf.substr(0, buf.find('\0'));
    }
  }
  H5Tclose(type);
  H5Aclose(a);
  return out;
}

std::vector<MatChannel> ReadGroup(hid_t file, const char* group_name) {
  std::vector<MatChannel> out;
  if (H5Lexists(file, group_name, H5P_DEFAULT) <= 0) return out;
  hid_t group = H5Gopen2(file, group_name, H5P_DEFAULT);
  if (group < 0) return out;
  H5G_info_t gi;
  H5Gget_info(group, &gi);
  for (hsize_t i = 0; i < gi.nlinks; ++i) {
    char name[512];
    if (H5Lget_name_by_idx(group, ".", H5_INDEX_NAME, H5_ITER_INC, i, name, sizeof name, H5P_DEFAULT) < 0) continue;
    hid_t ds = H5Dopen2(group, name, H5P_DEFAULT);
    if (ds < 0) continue;
    hid_t space = H5Dget_space(ds);
    if (H5Sget_simple_extent_ndims(space) == 1) {
      hsize_t n = 0;
      H5Sget_simple_extent_dims(space, &n, nullptr);
      MatChannel c;
      c.name = name;
      c.data.resize(n);
      if (n) H5Dread(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, c.data.data());
      c.unit = ReadStringAttribute(ds, "unit");
      c.description = ReadStringAttribute(ds, "description");
      out.push_back(std::move(c));
    }
    H5Sclose(space);
    H5Dclose(ds);
  }
  H5Gclose(group);
  return out;
}

}  // namespace

std::string MatlabName(const std::string& name, std::set<std::string>* taken) {
  std::string s;
  for (char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
    s += ok ? c : '_';
  }
  if (s.empty() || !((s[0] >= 'a' && s[0] <= 'z') || (s[0] >= 'A' && s[0] <= 'Z'))) s = "x" + s;
  if (s.size() > 63) s.resize(63);
  if (taken) {
    std::string base = s;
    for (int k = 2; taken->count(s); ++k) {
      std::string suffix = fmt::format("_{}", k);
      s = base.substr(0, std::min<std::size_t>(base.size(), 63 - suffix.size())) + suffix;
    }
    taken->insert(s);
  }
  return s;
}

// --- reading -----------------------------------------------------------------------------------

MatFile::MatFile(const std::string& path) : path_(path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec))
    throw ConfigError(fmt::format("{}: file not found (a MATLAB .mat file)", path));
  mat_t* m = Mat_Open(path.c_str(), MAT_ACC_RDONLY);
  if (!m)
    throw ConfigError(fmt::format("{}: not a MATLAB .mat file (matio cannot open it as MAT v4, v5/v7 or v7.3); "
                                  "save it with MATLAB save(..., '-v7') or scipy.io.savemat",
                                  path));
  mat_ = m;
  while (matvar_t* v = Mat_VarReadNextInfo(m)) {
    if (v->name) {
      names_.emplace_back(v->name);
      info_[v->name] = {ClassName(v), SizeText(v)};
    }
    Mat_VarFree(v);
  }
}

MatFile::~MatFile() {
  if (mat_) Mat_Close(static_cast<mat_t*>(mat_));
}

bool MatFile::Has(const std::string& name) const { return info_.count(name) > 0; }
std::string MatFile::ClassOf(const std::string& name) const { return Has(name) ? info_.at(name).first : ""; }
std::string MatFile::SizeOf(const std::string& name) const { return Has(name) ? info_.at(name).second : ""; }

std::string MatFile::Listing() const {
  std::string s;
  for (const auto& n : names_) s += fmt::format("{}{} ({} {})", s.empty() ? "" : ", ", n, ClassOf(n), SizeOf(n));
  return s.empty() ? "none (the file holds no variables)" : s;
}

void MatFile::Fail(const std::string& name, const std::string& what, const std::string& problem) const {
  throw ConfigError(fmt::format("{}: variable '{}'{}: {}", path_, name, what.empty() ? "" : " (" + what + ")", problem));
}

MatMatrix MatFile::Matrix(const std::string& name, const std::string& what) const {
  if (!Has(name))
    Fail(name, what, fmt::format("no such variable; the file holds: {}", Listing()));
  mat_t* m = static_cast<mat_t*>(mat_);
  matvar_t* v = Mat_VarRead(m, name.c_str());
  if (!v) Fail(name, what, "cannot be read (damaged file?)");
  struct Free {
    matvar_t* v;
    ~Free() { Mat_VarFree(v); }
  } guard{v};
  if (v->isLogical || !IsNumericClass(v->class_type))
    Fail(name, what, fmt::format("is of class {} ({}); expected a numeric (double) array", ClassName(v), SizeText(v)));
  if (v->isComplex) Fail(name, what, fmt::format("is complex ({}); expected real numbers", SizeText(v)));
  if (v->rank != 2) Fail(name, what, fmt::format("has {} dimensions ({}); expected a 2-D array", v->rank, SizeText(v)));
  MatMatrix r;
  r.name = name;
  r.rows = v->dims[0];
  r.cols = v->dims[1];
  const std::size_t n = r.rows * r.cols;
  if (n == 0) Fail(name, what, fmt::format("is empty ({})", SizeText(v)));
  if (!v->data) Fail(name, what, "has no data");
  switch (v->class_type) {
    case MAT_C_DOUBLE: Convert<double>(v->data, n, r.data); break;
    case MAT_C_SINGLE: Convert<float>(v->data, n, r.data); break;
    case MAT_C_INT8: Convert<std::int8_t>(v->data, n, r.data); break;
    case MAT_C_UINT8: Convert<std::uint8_t>(v->data, n, r.data); break;
    case MAT_C_INT16: Convert<std::int16_t>(v->data, n, r.data); break;
    case MAT_C_UINT16: Convert<std::uint16_t>(v->data, n, r.data); break;
    case MAT_C_INT32: Convert<std::int32_t>(v->data, n, r.data); break;
    case MAT_C_UINT32: Convert<std::uint32_t>(v->data, n, r.data); break;
    case MAT_C_INT64: Convert<std::int64_t>(v->data, n, r.data); break;
    case MAT_C_UINT64: Convert<std::uint64_t>(v->data, n, r.data); break;
    default: Fail(name, what, "unsupported numeric class");
  }
  for (std::size_t k = 0; k < n; ++k)
    if (!std::isfinite(r.data[k]))
      Fail(name, what, fmt::format("element {} (row {}, column {}) is {}; expected finite numbers", k + 1,
                                   k % r.rows + 1, k / r.rows + 1, r.data[k]));
  return r;
}

std::vector<double> MatFile::Vector(const std::string& name, const std::string& what, std::size_t min_length,
                                    const std::string& shape_hint) const {
  MatMatrix m = Matrix(name, what);
  if (!m.is_vector())
    Fail(name, what, fmt::format("is {}x{}; expected a vector (N×1 or 1×N){}", m.rows, m.cols,
                                 shape_hint.empty() ? "" : ": " + shape_hint));
  if (m.length() < min_length)
    Fail(name, what, fmt::format("has {} element(s); expected at least {}", m.length(), min_length));
  return m.data;
}

double MatFile::Scalar(const std::string& name, const std::string& what) const {
  MatMatrix m = Matrix(name, what);
  if (m.length() != 1) Fail(name, what, fmt::format("is {}x{}; expected a scalar (1×1)", m.rows, m.cols));
  return m.data[0];
}

// --- writing -----------------------------------------------------------------------------------

RunSignals ReadRunSignals(const std::string& path) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (file < 0) throw std::runtime_error(fmt::format("{}: cannot open as HDF5", path));
  RunSignals r;
  if (H5Lexists(file, "signals", H5P_DEFAULT) <= 0) {
    H5Fclose(file);
    throw std::runtime_error(fmt::format("{}: no /signals group (not an rths signals file)", path));
  }
  r.scenario = ReadStringAttribute(file, "scenario");
  r.rths_version = ReadStringAttribute(file, "rths_version");
  if (H5Aexists(file, "rate_hz") > 0) {
    hid_t a = H5Aopen(file, "rate_hz", H5P_DEFAULT);
    H5Aread(a, H5T_NATIVE_DOUBLE, &r.rate_hz);
    H5Aclose(a);
  }
  r.signals = ReadGroup(file, "signals");
  r.realtime = ReadGroup(file, "realtime");
  H5Fclose(file);
  return r;
}

ExportInfo WriteRunMat(const std::string& out, const RunSignals& run, const nlohmann::json& summary) {
  ExportInfo info;
  info.file = out;
  const std::string header = fmt::format("MATLAB 5.0 MAT-file, written by rths {} (scenario {})", run.rths_version,
                                         run.scenario);
  mat_t* m = Mat_CreateVer(out.c_str(), header.c_str(), MAT_FT_MAT5);
  if (!m) throw std::runtime_error(fmt::format("{}: cannot create the .mat file", out));
  auto write = [&](matvar_t* v, const std::string& what) {
    if (!v) {
      Mat_Close(m);
      throw std::runtime_error(fmt::format("{}: cannot create the variable {}", out, what));
    }
    const int st = Mat_VarWrite(m, v, MAT_COMPRESSION_ZLIB);
    Mat_VarFree(v);
    if (st != 0) {
      Mat_Close(m);
      throw std::runtime_error(fmt::format("{}: cannot write the variable {}", out, what));
    }
  };
  std::set<std::string> taken(std::begin(kReserved), std::end(kReserved));
  const std::size_t n = run.signals.empty() ? 0 : run.signals.front().data.size();
  for (const auto& c : run.signals)
    if (c.data.size() != n)
      throw std::runtime_error(fmt::format("{}: channel {} has {} samples, others {}", out, c.name, c.data.size(), n));
  info.samples = n;
  info.channels = run.signals.size();
  // t: the recording's own time channel "t" when it has one, else k / rate_hz.
  const MatChannel* time_channel = nullptr;
  for (const auto& c : run.signals)
    if (c.name == "t") time_channel = &c;
  std::vector<double> t(n);
  for (std::size_t k = 0; k < n; ++k) t[k] = run.rate_hz > 0 ? static_cast<double>(k) / run.rate_hz : static_cast<double>(k);
  write(DoubleVar("t", n, 1, time_channel ? time_channel->data.data() : t.data()), "t");
  std::vector<std::pair<std::string, matvar_t*>> units, descriptions, channels;
  if (!time_channel) {
    units.emplace_back("t", CharVar(nullptr, "s"));
    descriptions.emplace_back("t", CharVar(nullptr, "time"));
    channels.emplace_back("t", CharVar(nullptr, ""));
  }
  for (const auto& c : run.signals) {
    if (&c == time_channel) {
      units.emplace_back("t", CharVar(nullptr, c.unit));
      descriptions.emplace_back("t", CharVar(nullptr, c.description));
      channels.emplace_back("t", CharVar(nullptr, c.name));
      continue;
    }
    const std::string mn = MatlabName(c.name, &taken);
    if (mn != c.name) info.renamed[c.name] = mn;
    write(DoubleVar(mn.c_str(), n, 1, c.data.data()), mn);
    units.emplace_back(mn, CharVar(nullptr, c.unit));
    descriptions.emplace_back(mn, CharVar(nullptr, c.description));
    channels.emplace_back(mn, CharVar(nullptr, c.name));
  }
  write(StructVar("units", units), "units");
  write(StructVar("descriptions", descriptions), "descriptions");
  write(StructVar("channels", channels), "channels");
  if (!run.realtime.empty()) {
    std::set<std::string> rt_taken;
    std::vector<std::pair<std::string, matvar_t*>> fields;
    for (const auto& c : run.realtime)
      fields.emplace_back(MatlabName(c.name, &rt_taken), DoubleVar(nullptr, c.data.size(), 1, c.data.data()));
    write(StructVar("realtime", fields), "realtime");
  }
  if (!summary.is_null()) write(JsonVar("summary", summary), "summary");
  write(CharVar("rths_version", run.rths_version), "rths_version");
  write(CharVar("scenario", run.scenario), "scenario");
  write(DoubleVar("rate_hz", 1, 1, &run.rate_hz), "rate_hz");
  if (Mat_Close(m) != 0) throw std::runtime_error(fmt::format("{}: error closing the .mat file", out));
  return info;
}

ExportInfo ExportRunToMat(const std::string& run_dir, std::string out) {
  const fs::path dir(run_dir);
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw ConfigError(fmt::format("{}: not a run directory (rths export --mat takes the directory of `rths run --out`)", run_dir));
  const fs::path h5 = dir / "signals.h5", js = dir / "summary.json";
  if (!fs::is_regular_file(h5, ec))
    throw ConfigError(fmt::format("{}: no such file (the run wrote no signals; rths export --mat needs signals.h5)", h5.string()));
  nlohmann::json summary;
  if (fs::is_regular_file(js, ec)) {
    std::ifstream f(js);
    try {
      summary = nlohmann::json::parse(f);
    } catch (const nlohmann::json::parse_error& e) {
      throw ConfigError(fmt::format("{}: not valid JSON: {}", js.string(), e.what()));
    }
  } else {
    throw ConfigError(fmt::format("{}: no such file (rths export --mat needs the run's summary.json)", js.string()));
  }
  if (out.empty()) {
    std::string stem = fs::absolute(dir).lexically_normal().filename().string();
    if (stem.empty()) stem = fs::absolute(dir).lexically_normal().parent_path().filename().string();
    out = (dir / (stem + ".mat")).string();
  }
  RunSignals run;
  try {
    run = ReadRunSignals(h5.string());
  } catch (const std::runtime_error& e) {
    throw ConfigError(e.what());
  }
  return WriteRunMat(out, run, summary);
}

}  // namespace rths::matlab

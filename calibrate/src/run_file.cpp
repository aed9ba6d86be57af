/// \file run_file.cpp
/// \brief HDF5 run-file reader and synthetic-run writer (C API of HDF5, wrapped in this file only).
///
/// Everything that depends on where issue 4 and issue 3 put things is in this file: the dataset names
/// (kAveraging*, kSummary*) and read_metadata(), which finds the diameters and materials. Adapt here.
#include "calibrate/run_file.hpp"

#include <hdf5.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <numbers>
#include <optional>
#include <sstream>
#include <string_view>
#include <utility>

#include <toml++/toml.h>

#include "calibrate/error.hpp"
#include "calibrate/hash.hpp"
#include "ssdrag/detail/atomic_file.hpp"
#include "ssdrag/detail/number_text.hpp"

namespace ssdrag::calibrate {
namespace {

constexpr const char* kEdge = "/averaging/edge";
constexpr const char* kSteady = "/averaging/steady";
constexpr const char* kOmega = "/averaging/omega";
constexpr const char* kAlphaS = "/averaging/alpha_s";
constexpr const char* kTStart = "/averaging/t_start";
constexpr const char* kTEnd = "/averaging/t_end";
constexpr const char* kOmegaMean = "/summary/omega_mean";
constexpr const char* kOmegaSem = "/summary/omega_sem";
constexpr const char* kAlphaSMean = "/summary/alpha_s_mean";
constexpr std::array<const char*, 3> kCaseTextAttributes = {"case", "case_toml", "case_text"};
constexpr std::array<const char*, 2> kSmallAttributes = {"d_s", "diameter_small"};
constexpr std::array<const char*, 2> kBigAttributes = {"d_b", "diameter_big"};

/// Turns HDF5's automatic error printing off while alive (errors become exceptions here).
class SilenceHdf5 {
 public:
  SilenceHdf5() {
    H5Eget_auto2(H5E_DEFAULT, &func_, &data_);
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
  ~SilenceHdf5() { H5Eset_auto2(H5E_DEFAULT, func_, data_); }
  SilenceHdf5(const SilenceHdf5&) = delete;
  SilenceHdf5& operator=(const SilenceHdf5&) = delete;

 private:
  H5E_auto2_t func_ = nullptr;
  void* data_ = nullptr;
};

/// An HDF5 identifier closed with `close` on destruction.
class Handle {
 public:
  Handle(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  ~Handle() {
    if (id_ >= 0) close_(id_);
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  [[nodiscard]] hid_t get() const { return id_; }
  [[nodiscard]] bool valid() const { return id_ >= 0; }

 private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

bool path_exists(hid_t file, const std::string& path) {
  // H5Lexists needs every intermediate group to exist: walk the path.
  std::size_t pos = 1;
  while (true) {
    const std::size_t next = path.find('/', pos);
    const std::string prefix = path.substr(0, next);
    if (H5Lexists(file, prefix.c_str(), H5P_DEFAULT) <= 0) return false;
    if (next == std::string::npos) return true;
    pos = next + 1;
  }
}

struct Array {
  std::vector<double> values;
  std::vector<hsize_t> dims;
};

Array read_array(hid_t file, const std::string& file_name, const char* name) {
  Handle dset(H5Dopen2(file, name, H5P_DEFAULT), H5Dclose);
  if (!dset.valid()) throw DataError(file_name + ": cannot open dataset " + name);
  Handle space(H5Dget_space(dset.get()), H5Sclose);
  const int rank = H5Sget_simple_extent_ndims(space.get());
  if (rank < 0) throw DataError(file_name + ": cannot read the shape of " + name);
  Array out;
  out.dims.assign(static_cast<std::size_t>(rank), 0);
  if (rank > 0) H5Sget_simple_extent_dims(space.get(), out.dims.data(), nullptr);
  std::size_t n = 1;
  for (hsize_t d : out.dims) n *= static_cast<std::size_t>(d);
  out.values.assign(n, 0.0);
  if (n > 0 && H5Dread(dset.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.values.data()) < 0) {
    throw DataError(file_name + ": cannot read dataset " + name + " as numbers");
  }
  return out;
}

Array read_required(hid_t file, const std::string& file_name, const char* name, std::size_t rank) {
  if (!path_exists(file, name)) throw DataError(file_name + ": missing dataset " + name + " (issue-4 layout)");
  Array a = read_array(file, file_name, name);
  if (a.dims.size() != rank) {
    throw DataError(file_name + ": dataset " + name + " has rank " + std::to_string(a.dims.size()) +
                    ", expected " + std::to_string(rank));
  }
  return a;
}

std::optional<std::string> read_string_attribute(hid_t object, const char* name) {
  if (H5Aexists(object, name) <= 0) return std::nullopt;
  Handle attr(H5Aopen(object, name, H5P_DEFAULT), H5Aclose);
  if (!attr.valid()) return std::nullopt;
  Handle type(H5Aget_type(attr.get()), H5Tclose);
  if (H5Tget_class(type.get()) != H5T_STRING) return std::nullopt;
  if (H5Tis_variable_str(type.get()) > 0) {
    Handle mem(H5Tcopy(H5T_C_S1), H5Tclose);
    H5Tset_size(mem.get(), H5T_VARIABLE);
    H5Tset_cset(mem.get(), H5Tget_cset(type.get()));
    char* text = nullptr;
    if (H5Aread(attr.get(), mem.get(), static_cast<void*>(&text)) < 0 || text == nullptr) return std::nullopt;
    std::string out(text);
    H5free_memory(text);
    return out;
  }
  const std::size_t size = H5Tget_size(type.get());
  std::string out(size, '\0');
  Handle mem(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(mem.get(), size);
  if (H5Aread(attr.get(), mem.get(), out.data()) < 0) return std::nullopt;
  const std::size_t end = out.find('\0');
  if (end != std::string::npos) out.resize(end);
  return out;
}

std::optional<double> read_number_attribute(hid_t object, const char* name) {
  if (H5Aexists(object, name) <= 0) return std::nullopt;
  Handle attr(H5Aopen(object, name, H5P_DEFAULT), H5Aclose);
  if (!attr.valid()) return std::nullopt;
  Handle type(H5Aget_type(attr.get()), H5Tclose);
  const H5T_class_t cls = H5Tget_class(type.get());
  if (cls != H5T_FLOAT && cls != H5T_INTEGER) return std::nullopt;
  Handle space(H5Aget_space(attr.get()), H5Sclose);
  if (H5Sget_simple_extent_npoints(space.get()) != 1) return std::nullopt;
  double value = 0.0;
  if (H5Aread(attr.get(), H5T_NATIVE_DOUBLE, &value) < 0) return std::nullopt;
  return value;
}

template <std::size_t N>
std::optional<double> first_number(hid_t object, const std::array<const char*, N>& names) {
  for (const char* n : names) {
    if (auto v = read_number_attribute(object, n)) return v;
  }
  return std::nullopt;
}

/// A number in its shortest round-trip form; integers as the double they are (2500 and 2500.0, 1000000000 and
/// 1.0e9 read the same), -0 as 0.
void append_number(double v, std::string& out) {
  if (v == 0.0) v = 0.0;  // -0 -> 0
  out += ssdrag::detail::shortest_round_trip(v);
}

/// A quoted string with ", \ and control characters escaped, so that the text stays one line and unambiguous.
void append_quoted(std::string_view text, std::string& out) {
  out += '"';
  for (char c : text) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\r': out += "\\r"; break;
      case '\t': out += "\\t"; break;
      default: out += c;
    }
  }
  out += '"';
}

/// A TOML value as compact JSON-like text on one line, tables with their keys in order and numbers in their
/// shortest round-trip form (0.2, not 0.20000000000000001): readable in a model file's provenance, and equal
/// exactly when the values are.
void append_one_line(const toml::node& node, std::string& out) {
  if (const auto* t = node.as_table()) {
    out += '{';
    bool first = true;
    for (const auto& [key, value] : *t) {
      if (!first) out += ',';
      first = false;
      append_quoted(key.str(), out);
      out += ':';
      append_one_line(value, out);
    }
    out += '}';
  } else if (const auto* a = node.as_array()) {
    out += '[';
    for (std::size_t i = 0; i < a->size(); ++i) {
      if (i > 0) out += ',';
      append_one_line(*a->get(i), out);
    }
    out += ']';
  } else if (const auto* d = node.as_floating_point()) {
    append_number(d->get(), out);
  } else if (const auto* i = node.as_integer()) {
    constexpr std::int64_t exact = std::int64_t{1} << 53;  // integers a double holds exactly
    if (i->get() >= -exact && i->get() <= exact) {
      append_number(static_cast<double>(i->get()), out);
    } else {
      out += std::to_string(i->get());
    }
  } else if (const auto* b = node.as_boolean()) {
    out += b->get() ? "true" : "false";
  } else if (const auto* str = node.as_string()) {
    append_quoted(str->get(), out);
  } else {  // dates and times: TOML's own text
    std::ostringstream os;
    node.visit([&](auto&& n) { os << n; });
    out += os.str();
  }
}

/// A material name: bare when it is a TOML bare key (letters, digits, '_', '-'; the usual names, whose text
/// stays as before), quoted otherwise, so that a name holding '{', ';' or '=' is not read as the text around it.
void append_name(std::string_view name, std::string& out) {
  const bool bare = !name.empty() && std::all_of(name.begin(), name.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
  });
  if (bare) {
    out += name;
  } else {
    append_quoted(name, out);
  }
}

std::string one_line(const toml::node& node) {
  std::string out;
  append_one_line(node, out);
  return out;
}

/// Diameters and materials from the case TOML text (issue 3's case format).
void metadata_from_case(RunData& run) {
  toml::table tbl;
  try {
    tbl = toml::parse(run.case_text, std::string_view{run.path});
  } catch (const toml::parse_error& e) {
    std::ostringstream os;
    os << run.path << ": the case text stored in the run file is not valid TOML: " << e.description() << " (line "
       << e.source().begin.line << ")";
    throw DataError(os.str());
  }
  const auto db = tbl["big"]["diameter"].value<double>();
  const auto ds = tbl["stream"]["diameter"].value<double>();
  if (!db) throw DataError(run.path + ": case text has no number [big].diameter (needed for r and Delta*)");
  if (!ds) throw DataError(run.path + ": case text has no number [stream].diameter (needed for r and Delta*)");
  run.d_big_m = *db;
  run.d_small_m = *ds;
  run.metadata_source = "case TOML ([big].diameter, [stream].diameter)";
  std::string mats;
  for (const char* part : {"big", "stream"}) {
    const auto name = tbl[part]["material"].value<std::string>();
    mats += std::string(part) + "=";
    if (name) {
      append_name(*name, mats);
      if (const auto* m = tbl["materials"][*name].node()) mats += one_line(*m);
    }
    mats += ";";
  }
  if (const auto* c = tbl["contact"].node()) mats += "contact=" + one_line(*c);
  run.materials = mats;
}

void read_metadata(hid_t file, RunData& run) {
  for (const char* n : kCaseTextAttributes) {
    if (auto text = read_string_attribute(file, n)) {
      run.case_text = *text;
      break;
    }
  }
  // 1. root attributes, 2. a /case group's attributes, 3. the case TOML text.
  auto try_attributes = [&](hid_t object, const char* where) {
    const auto ds = first_number(object, kSmallAttributes);
    const auto db = first_number(object, kBigAttributes);
    if (!ds || !db) return false;
    run.d_small_m = *ds;
    run.d_big_m = *db;
    run.metadata_source = where;
    if (auto m = read_string_attribute(object, "materials")) run.materials = *m;
    return true;
  };
  bool found = try_attributes(file, "root attributes d_s, d_b");
  if (!found && path_exists(file, "/case")) {
    Handle group(H5Gopen2(file, "/case", H5P_DEFAULT), H5Gclose);
    if (group.valid()) found = try_attributes(group.get(), "/case group attributes d_s, d_b");
  }
  if (!found) {
    if (run.case_text.empty()) {
      throw DataError(run.path +
                      ": cannot find the particle diameters: no root attributes d_s/d_b, no /case group with them, "
                      "and no case TOML text in a root attribute 'case'");
    }
    metadata_from_case(run);
  } else if (run.materials.empty() && !run.case_text.empty()) {
    // Diameters from attributes, materials still from the case text when it parses.
    try {
      RunData tmp;
      tmp.path = run.path;
      tmp.case_text = run.case_text;
      metadata_from_case(tmp);
      run.materials = tmp.materials;
    } catch (const DataError&) {
    }
  }
  // The stream's width from the case text, wherever the diameters came from (the CV-width rule needs it).
  if (!run.case_text.empty()) {
    try {
      const toml::table tbl = toml::parse(run.case_text);
      if (const auto w = tbl["stream"]["width"].value<double>(); w && *w > 0.0) run.stream_width_m = *w;
    } catch (const toml::parse_error&) {
    }
  }
  if (!(run.d_small_m > 0.0) || !(run.d_big_m > 0.0) || !std::isfinite(run.d_small_m) ||
      !std::isfinite(run.d_big_m)) {
    std::ostringstream os;
    os << run.path << ": particle diameters must be positive and finite, got d_s = " << run.d_small_m
       << " m, d_b = " << run.d_big_m << " m (from " << run.metadata_source << ")";
    throw DataError(os.str());
  }
  run.case_hash = "sha256:" + (run.case_text.empty() ? sha256_file_hex(run.path) : sha256_hex(run.case_text));
}

// ---- writing ----

void write_dataset(hid_t file, const char* name, const std::vector<double>& values, std::vector<hsize_t> dims,
                   const char* units) {
  Handle space(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), H5Sclose);
  Handle lcpl(H5Pcreate(H5P_LINK_CREATE), H5Pclose);
  H5Pset_create_intermediate_group(lcpl.get(), 1);
  Handle dset(H5Dcreate2(file, name, H5T_IEEE_F64LE, space.get(), lcpl.get(), H5P_DEFAULT, H5P_DEFAULT), H5Dclose);
  if (!dset.valid()) throw DataError(std::string("cannot create dataset ") + name);
  if (!values.empty() &&
      H5Dwrite(dset.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) < 0) {
    throw DataError(std::string("cannot write dataset ") + name);
  }
  Handle tstr(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(tstr.get(), H5T_VARIABLE);
  Handle aspace(H5Screate(H5S_SCALAR), H5Sclose);
  Handle attr(H5Acreate2(dset.get(), "units", tstr.get(), aspace.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  const char* u = units;
  H5Awrite(attr.get(), tstr.get(), static_cast<const void*>(&u));
}

void write_int_dataset(hid_t file, const char* name, const std::vector<int>& values) {
  const hsize_t n = values.size();
  Handle space(H5Screate_simple(1, &n, nullptr), H5Sclose);
  Handle lcpl(H5Pcreate(H5P_LINK_CREATE), H5Pclose);
  H5Pset_create_intermediate_group(lcpl.get(), 1);
  Handle dset(H5Dcreate2(file, name, H5T_STD_U8LE, space.get(), lcpl.get(), H5P_DEFAULT, H5P_DEFAULT), H5Dclose);
  if (!dset.valid()) throw DataError(std::string("cannot create dataset ") + name);
  if (n > 0 && H5Dwrite(dset.get(), H5T_NATIVE_INT, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) < 0) {
    throw DataError(std::string("cannot write dataset ") + name);
  }
}

void write_string_attribute(hid_t object, const char* name, const std::string& value) {
  Handle tstr(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(tstr.get(), H5T_VARIABLE);
  H5Tset_cset(tstr.get(), H5T_CSET_UTF8);
  Handle aspace(H5Screate(H5S_SCALAR), H5Sclose);
  Handle attr(H5Acreate2(object, name, tstr.get(), aspace.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  const char* c = value.c_str();
  if (H5Awrite(attr.get(), tstr.get(), static_cast<const void*>(&c)) < 0) {
    throw DataError(std::string("cannot write attribute ") + name);
  }
}

void write_number_attribute(hid_t object, const char* name, double value) {
  Handle aspace(H5Screate(H5S_SCALAR), H5Sclose);
  Handle attr(H5Acreate2(object, name, H5T_IEEE_F64LE, aspace.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  if (H5Awrite(attr.get(), H5T_NATIVE_DOUBLE, &value) < 0) throw DataError(std::string("cannot write attribute ") + name);
}

}  // namespace

RunData read_run_file(const std::filesystem::path& path) {
  SilenceHdf5 silence;
  RunData run;
  run.path = path.string();
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw DataError(run.path + ": no such file");
  if (H5Fis_hdf5(run.path.c_str()) <= 0) throw DataError(run.path + ": not an HDF5 file");
  Handle file(H5Fopen(run.path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  if (!file.valid()) throw DataError(run.path + ": cannot open the HDF5 file");
  const hid_t f = file.get();

  run.edge_m = read_required(f, run.path, kEdge, 1).values;
  const std::size_t m = run.edge_m.size();
  // Issue 4 stores L in metres; a file that stores it in units of d_s + d_b says so in its units attribute.
  bool edge_in_sum_of_diameters = false;
  {
    Handle dset(H5Dopen2(f, kEdge, H5P_DEFAULT), H5Dclose);
    if (auto units = read_string_attribute(dset.get(), "units")) {
      if (*units == "1" || *units == "d_s+d_b" || *units == "d_s + d_b" || *units == "(d_s+d_b)") {
        edge_in_sum_of_diameters = true;
      } else if (*units != "m") {
        throw DataError(run.path + ": " + kEdge + " has units '" + *units + "'; expected 'm' or 'd_s+d_b'");
      }
    }
  }
  const Array steady = read_required(f, run.path, kSteady, 1);
  const std::size_t w = steady.values.size();
  run.steady.reserve(w);
  for (double s : steady.values) run.steady.push_back(s != 0.0 ? 1 : 0);
  const Array omega = read_required(f, run.path, kOmega, 2);
  if (omega.dims[0] != w || omega.dims[1] != m) {
    throw DataError(run.path + ": " + kOmega + " has shape [" + std::to_string(omega.dims[0]) + "," +
                    std::to_string(omega.dims[1]) + "], expected [windows=" + std::to_string(w) +
                    ",edges=" + std::to_string(m) + "]");
  }
  run.omega = omega.values;
  if (path_exists(f, kAlphaS)) {
    const Array a = read_array(f, run.path, kAlphaS);
    if (a.dims.size() == 2 && a.dims[0] == w && a.dims[1] == m) run.alpha_s = a.values;
  }
  for (auto [name, dest] : {std::pair{kTStart, &run.t_start}, std::pair{kTEnd, &run.t_end}}) {
    if (path_exists(f, name)) {
      Array a = read_array(f, run.path, name);
      if (a.values.size() == w) *dest = std::move(a.values);
    }
  }
  for (auto [name, dest] : {std::pair{kOmegaMean, &run.omega_mean}, std::pair{kOmegaSem, &run.omega_sem},
                            std::pair{kAlphaSMean, &run.alpha_s_mean}}) {
    Array a = read_required(f, run.path, name, 1);
    if (a.values.size() != m) {
      throw DataError(run.path + ": " + name + " has " + std::to_string(a.values.size()) + " entries, expected " +
                      std::to_string(m) + " (one per CV edge)");
    }
    *dest = std::move(a.values);
  }
  read_metadata(f, run);
  const double sum = run.d_small_m + run.d_big_m;
  if (edge_in_sum_of_diameters) {
    for (double& l : run.edge_m) l *= sum;
  }
  for (std::size_t e = 0; e < m; ++e) {
    const double dstar = run.edge_m[e] / sum;
    if (!(dstar > 0.1 && dstar <= 100.0)) {
      std::ostringstream os;
      os << run.path << ": CV edge " << e << " is L = " << run.edge_m[e] << " m, Delta* = L/(d_s+d_b) = " << dstar
         << ", implausible; check the units of " << kEdge << " (metres expected) and the diameters (from "
         << run.metadata_source << ")";
      throw DataError(os.str());
    }
  }
  return run;
}

namespace {

/// The run's datasets and attributes into the open file `f`.
void write_run_contents(hid_t f, const RunData& run, const RunWriteOptions& options) {
  const std::size_t m = run.edges();
  const std::size_t w = run.windows();
  const std::vector<hsize_t> dm{m}, dw{w}, dwm{w, m}, dwm3{w, m, 3};
  write_dataset(f, kEdge, run.edge_m, dm, "m");
  write_int_dataset(f, kSteady, run.steady);
  write_dataset(f, kOmega, run.omega, dwm, "1");
  if (!run.alpha_s.empty()) write_dataset(f, kAlphaS, run.alpha_s, dwm, "1");
  if (!run.t_start.empty()) write_dataset(f, kTStart, run.t_start, dw, "s");
  if (!run.t_end.empty()) write_dataset(f, kTEnd, run.t_end, dw, "s");
  write_dataset(f, kOmegaMean, run.omega_mean, dm, "1");
  write_dataset(f, kOmegaSem, run.omega_sem, dm, "1");
  write_dataset(f, kAlphaSMean, run.alpha_s_mean, dm, "1");
  if (options.full_layout) {
    std::vector<double> alpha_b(w * m), us(w * m * 3, 0.0), ub(w * m * 3, 0.0), fdem(w * m * 3, 0.0),
        fsy(w * m * 3, 0.0);
    const double vb = std::numbers::pi / 6.0 * run.d_big_m * run.d_big_m * run.d_big_m;
    for (std::size_t i = 0; i < w; ++i) {
      for (std::size_t j = 0; j < m; ++j) {
        const double l = run.edge_m[j];
        alpha_b[i * m + j] = std::min(1.0, vb / (l * l * l));
        const std::size_t k = (i * m + j) * 3 + 2;
        us[k] = -0.5;
        fsy[k] = -1.0;
        fdem[k] = -run.omega[i * m + j];
      }
    }
    write_dataset(f, "/averaging/alpha_b", alpha_b, dwm, "1");
    write_dataset(f, "/averaging/u_s", us, dwm3, "m s-1");
    write_dataset(f, "/averaging/u_b", ub, dwm3, "m s-1");
    write_dataset(f, "/averaging/F_dem", fdem, dwm3, "N m-3");
    write_dataset(f, "/averaging/F_sy", fsy, dwm3, "N m-3");
  }
  if (options.diameter_attributes) {
    write_number_attribute(f, "d_s", run.d_small_m);
    write_number_attribute(f, "d_b", run.d_big_m);
    if (!run.materials.empty()) write_string_attribute(f, "materials", run.materials);
  }
  if (!run.case_text.empty()) write_string_attribute(f, "case", run.case_text);
  if (!options.note.empty()) write_string_attribute(f, "synthetic", options.note);
}

}  // namespace

void write_run_file(const RunData& run, const std::filesystem::path& path, const RunWriteOptions& options) {
  SilenceHdf5 silence;
  if (run.omega.size() != run.windows() * run.edges()) {
    throw DataError(path.string() + ": omega must have windows x edges entries");
  }
  // Written as PATH.tmp.PID and renamed over PATH (the closure's rule for outputs: a link written through, a
  // device or a file its user may not write refused), so a failed or killed write leaves no half run file.
  const ssdrag::detail::OutputTarget target = ssdrag::detail::output_target(path);
  if (!target.refusal.empty()) throw DataError(path.string() + " " + target.refusal);
  const std::filesystem::path tmp = ssdrag::detail::temporary_path_for(target.path);
  try {
    Handle file(H5Fcreate(tmp.string().c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose);
    if (!file.valid()) throw DataError(path.string() + ": cannot create the HDF5 file " + tmp.string());
    write_run_contents(file.get(), run, options);
    if (H5Fflush(file.get(), H5F_SCOPE_LOCAL) < 0) throw DataError(path.string() + ": cannot flush " + tmp.string());
  } catch (...) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw;
  }
  if (const std::string why = ssdrag::detail::rename_into_place_or_say_why(tmp, target.path, path, "run file");
      !why.empty()) {
    throw DataError(why);
  }
}

}  // namespace ssdrag::calibrate

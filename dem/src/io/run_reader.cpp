/// \file run_reader.cpp
/// \brief HDF5 reading (see run_reader.hpp).
#include "dem/io/run_reader.hpp"

#include <algorithm>
#include <cstring>
#include <numeric>

#include "h5.hpp"

namespace ssdrag::dem::io {

static_assert(sizeof(hid_t) == sizeof(std::int64_t), "RunReader stores hid_t as int64");

RunReader::RunReader(const std::string& path) : path_(path) {
  h5::quiet();
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) throw RunFileError(path + ": cannot open as an HDF5 run file");
  file_ = f;
}

RunReader::~RunReader() {
  if (file_ >= 0) H5Fclose(static_cast<hid_t>(file_));
}

bool RunReader::has(const std::string& object) const {
  if (object == "/") return true;
  // Check each prefix: H5Lexists fails on a missing intermediate group.
  std::size_t pos = 1;
  while (pos <= object.size()) {
    const std::size_t next = object.find('/', pos);
    const std::string prefix = object.substr(0, next);
    if (H5Lexists(static_cast<hid_t>(file_), prefix.c_str(), H5P_DEFAULT) <= 0) return false;
    if (next == std::string::npos) break;
    pos = next + 1;
  }
  return true;
}

namespace {
h5::Handle open_dataset(std::int64_t file, const std::string& path, const std::string& name) {
  return h5::check(H5Dopen2(static_cast<hid_t>(file), name.c_str(), H5P_DEFAULT), "open dataset " + name + " in " + path);
}
std::size_t element_count(hid_t ds) {
  h5::Handle space = h5::check(H5Dget_space(ds), "get dataspace");
  const hssize_t n = H5Sget_simple_extent_npoints(space);
  return n < 0 ? 0 : static_cast<std::size_t>(n);
}
template <class T>
std::vector<T> read_as(std::int64_t file, const std::string& path, const std::string& name, hid_t type) {
  h5::Handle ds = open_dataset(file, path, name);
  std::vector<T> v(element_count(ds));
  if (!v.empty()) h5::check(H5Dread(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), "read " + name + " in " + path);
  return v;
}
h5::Handle open_object(std::int64_t file, const std::string& path, const std::string& name) {
  return h5::check(H5Oopen(static_cast<hid_t>(file), name.c_str(), H5P_DEFAULT), "open " + name + " in " + path);
}
}  // namespace

std::vector<std::size_t> RunReader::dims(const std::string& dataset) const {
  h5::Handle ds = open_dataset(file_, path_, dataset);
  h5::Handle space = h5::check(H5Dget_space(ds), "get dataspace of " + dataset);
  const int rank = H5Sget_simple_extent_ndims(space);
  std::vector<hsize_t> d(static_cast<std::size_t>(std::max(rank, 0)));
  if (rank > 0) H5Sget_simple_extent_dims(space, d.data(), nullptr);
  return {d.begin(), d.end()};
}

std::vector<double> RunReader::doubles(const std::string& dataset) const {
  return read_as<double>(file_, path_, dataset, H5T_NATIVE_DOUBLE);
}

std::vector<std::uint64_t> RunReader::u64s(const std::string& dataset) const {
  return read_as<std::uint64_t>(file_, path_, dataset, H5T_NATIVE_UINT64);
}

std::vector<unsigned char> RunReader::raw(const std::string& dataset) const {
  h5::Handle ds = open_dataset(file_, path_, dataset);
  h5::Handle type = h5::check(H5Dget_type(ds), "get type of " + dataset);
  h5::Handle native = h5::check(H5Tget_native_type(type, H5T_DIR_ASCEND), "get native type of " + dataset);
  std::vector<unsigned char> v(element_count(ds) * H5Tget_size(native));
  if (!v.empty()) h5::check(H5Dread(ds, native, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), "read " + dataset);
  return v;
}

std::string RunReader::string_attribute(const std::string& object, const std::string& name) const {
  h5::Handle obj = open_object(file_, path_, object);
  h5::Handle a = h5::check(H5Aopen(obj, name.c_str(), H5P_DEFAULT), "open attribute " + name + " of " + object);
  h5::Handle type = h5::check(H5Aget_type(a), "get type of attribute " + name);
  if (H5Tget_class(type) != H5T_STRING) throw RunFileError(path_ + ": attribute " + name + " of " + object + " is not a string");
  if (H5Tis_variable_str(type) > 0) {
    h5::Handle mem = h5::check(H5Tcopy(H5T_C_S1), "copy string type");
    H5Tset_size(mem, H5T_VARIABLE);
    H5Tset_cset(mem, H5Tget_cset(type));
    char* p = nullptr;
    h5::check(H5Aread(a, mem, &p), "read attribute " + name);
    std::string s = p != nullptr ? p : "";
    h5::Handle space = h5::check(H5Aget_space(a), "get attribute space");
    H5Dvlen_reclaim(mem, space, H5P_DEFAULT, &p);
    return s;
  }
  const std::size_t n = H5Tget_size(type);
  std::string s(n, '\0');
  h5::check(H5Aread(a, type, s.data()), "read attribute " + name);
  s.resize(std::strlen(s.c_str()));
  return s;
}

double RunReader::double_attribute(const std::string& object, const std::string& name) const {
  h5::Handle obj = open_object(file_, path_, object);
  h5::Handle a = h5::check(H5Aopen(obj, name.c_str(), H5P_DEFAULT), "open attribute " + name + " of " + object);
  double v = 0.0;
  h5::check(H5Aread(a, H5T_NATIVE_DOUBLE, &v), "read attribute " + name);
  return v;
}

namespace {
herr_t collect_name(hid_t, const char* name, const H5L_info_t*, void* data) {
  static_cast<std::vector<std::string>*>(data)->emplace_back(name);
  return 0;
}
}  // namespace

std::vector<std::string> RunReader::members(const std::string& group) const {
  h5::Handle g = h5::check(H5Gopen2(static_cast<hid_t>(file_), group.c_str(), H5P_DEFAULT), "open group " + group);
  std::vector<std::string> names;
  h5::check(H5Literate(g, H5_INDEX_NAME, H5_ITER_INC, nullptr, collect_name, &names), "list group " + group);
  const auto numeric = [](const std::string& s) {
    return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
  };
  if (std::all_of(names.begin(), names.end(), numeric)) {
    std::sort(names.begin(), names.end(), [](const std::string& a, const std::string& b) { return std::stoull(a) < std::stoull(b); });
  }
  return names;
}

std::vector<std::string> RunReader::datasets(const std::string& group) const {
  std::vector<std::string> out;
  const std::string base = group == "/" ? "" : group;
  for (const std::string& m : members(group.empty() ? "/" : group)) {
    const std::string p = base + "/" + m;
    H5O_info_t info;
    h5::check(H5Oget_info_by_name(static_cast<hid_t>(file_), p.c_str(), &info, H5P_DEFAULT), "inspect " + p);
    if (info.type == H5O_TYPE_GROUP) {
      const auto sub = datasets(p);
      out.insert(out.end(), sub.begin(), sub.end());
    } else if (info.type == H5O_TYPE_DATASET) {
      out.push_back(p);
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace ssdrag::dem::io

/// \file h5.cpp
/// \brief HDF5 C API wrapper (see h5.hpp).
#include "h5.hpp"

#include <algorithm>
#include <numeric>

namespace ssdrag::dem::io::h5 {

void Handle::reset() {
  if (id_ < 0) return;
  switch (H5Iget_type(id_)) {
    case H5I_FILE: H5Fclose(id_); break;
    case H5I_GROUP: H5Gclose(id_); break;
    case H5I_DATASET: H5Dclose(id_); break;
    case H5I_DATASPACE: H5Sclose(id_); break;
    case H5I_DATATYPE: H5Tclose(id_); break;
    case H5I_ATTR: H5Aclose(id_); break;
    case H5I_GENPROP_LST: H5Pclose(id_); break;
    default: break;
  }
  id_ = -1;
}

void quiet() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }

Handle check(hid_t id, const std::string& what) {
  if (id < 0) throw RunFileError("HDF5: cannot " + what);
  return Handle(id);
}

void check(herr_t status, const std::string& what) {
  if (status < 0) throw RunFileError("HDF5: cannot " + what);
}

Handle create_file(const std::string& path) {
  quiet();
  return check(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), "create file " + path);
}

Handle open_file(const std::string& path, bool writable) {
  quiet();
  return check(H5Fopen(path.c_str(), writable ? H5F_ACC_RDWR : H5F_ACC_RDONLY, H5P_DEFAULT), "open file " + path);
}

Handle create_group(hid_t loc, const std::string& name) {
  return check(H5Gcreate2(loc, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), "create group " + name);
}

namespace {
void write_attr(hid_t loc, const std::string& name, hid_t type, const void* value) {
  Handle space = check(H5Screate(H5S_SCALAR), "create dataspace");
  Handle a = check(H5Acreate2(loc, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT), "create attribute " + name);
  check(H5Awrite(a, type, value), "write attribute " + name);
}
}  // namespace

void attr_string(hid_t loc, const std::string& name, const std::string& value) {
  Handle type = check(H5Tcopy(H5T_C_S1), "copy string type");
  check(H5Tset_size(type, H5T_VARIABLE), "set string size");
  check(H5Tset_cset(type, H5T_CSET_UTF8), "set string character set");
  const char* p = value.c_str();
  write_attr(loc, name, type, &p);
}

void attr_double(hid_t loc, const std::string& name, double value) { write_attr(loc, name, H5T_NATIVE_DOUBLE, &value); }
void attr_u64(hid_t loc, const std::string& name, std::uint64_t value) { write_attr(loc, name, H5T_NATIVE_UINT64, &value); }
void attr_i64(hid_t loc, const std::string& name, std::int64_t value) { write_attr(loc, name, H5T_NATIVE_INT64, &value); }

void write_dataset(hid_t loc, const std::string& name, hid_t type, const std::vector<hsize_t>& dims,
                   const void* data, const std::string& units, bool compress) {
  Handle space = check(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), "create dataspace for " + name);
  Handle dcpl = check(H5Pcreate(H5P_DATASET_CREATE), "create property list");
  const hsize_t total = std::accumulate(dims.begin(), dims.end(), hsize_t{1}, std::multiplies<>());
  if (compress && !dims.empty() && total >= 4096 && dims[0] > 0) {
    std::vector<hsize_t> chunk = dims;
    const hsize_t row = total / dims[0];
    chunk[0] = std::max<hsize_t>(1, std::min<hsize_t>(dims[0], 65536 / std::max<hsize_t>(row, 1)));
    check(H5Pset_chunk(dcpl, static_cast<int>(chunk.size()), chunk.data()), "set chunks of " + name);
    check(H5Pset_shuffle(dcpl), "set shuffle of " + name);
    check(H5Pset_deflate(dcpl, 4), "set deflate of " + name);
  }
  Handle ds = check(H5Dcreate2(loc, name.c_str(), type, space, H5P_DEFAULT, dcpl, H5P_DEFAULT), "create dataset " + name);
  if (total > 0) check(H5Dwrite(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), "write dataset " + name);
  if (!units.empty()) attr_string(ds, "units", units);
}

void write_scalar(hid_t loc, const std::string& name, hid_t type, const void* value, const std::string& units) {
  Handle space = check(H5Screate(H5S_SCALAR), "create dataspace for " + name);
  Handle ds = check(H5Dcreate2(loc, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                    "create dataset " + name);
  check(H5Dwrite(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, value), "write dataset " + name);
  if (!units.empty()) attr_string(ds, "units", units);
}

Appendable::Appendable(hid_t loc, const std::string& name, hid_t type, std::vector<hsize_t> row_dims,
                       hsize_t chunk_rows, const std::string& units)
    : type_(type), row_dims_(std::move(row_dims)), name_(name) {
  std::vector<hsize_t> dims{0}, maxdims{H5S_UNLIMITED}, chunk{std::max<hsize_t>(chunk_rows, 1)};
  for (const hsize_t d : row_dims_) { dims.push_back(d); maxdims.push_back(d); chunk.push_back(d); }
  Handle space = check(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), maxdims.data()),
                       "create dataspace for " + name);
  Handle dcpl = check(H5Pcreate(H5P_DATASET_CREATE), "create property list");
  check(H5Pset_chunk(dcpl, static_cast<int>(chunk.size()), chunk.data()), "set chunks of " + name);
  check(H5Pset_shuffle(dcpl), "set shuffle of " + name);
  check(H5Pset_deflate(dcpl, 4), "set deflate of " + name);
  ds_ = check(H5Dcreate2(loc, name.c_str(), type, space, H5P_DEFAULT, dcpl, H5P_DEFAULT), "create dataset " + name);
  if (!units.empty()) attr_string(ds_, "units", units);
}

void Appendable::append(const void* data, hsize_t rows) {
  if (rows == 0) return;
  std::vector<hsize_t> dims{rows_ + rows}, start{rows_}, count{rows};
  for (const hsize_t d : row_dims_) { dims.push_back(d); start.push_back(0); count.push_back(d); }
  check(H5Dset_extent(ds_, dims.data()), "extend dataset " + name_);
  Handle file_space = check(H5Dget_space(ds_), "get dataspace of " + name_);
  check(H5Sselect_hyperslab(file_space, H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr),
        "select rows of " + name_);
  Handle mem_space = check(H5Screate_simple(static_cast<int>(count.size()), count.data(), nullptr),
                           "create memory dataspace for " + name_);
  check(H5Dwrite(ds_, type_, mem_space, file_space, H5P_DEFAULT, data), "append to dataset " + name_);
  rows_ += rows;
}

}  // namespace ssdrag::dem::io::h5

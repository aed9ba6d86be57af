/// \file h5.cpp
/// \brief HDF5 C API wrapper (see h5.hpp).
#include "h5.hpp"

#include <algorithm>
#include <atomic>
#include <cstring>
#include <numeric>
#include <system_error>
#include <thread>

#include <zlib.h>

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

namespace {

/// The deflate level of every compressed dataset (H5Pset_deflate and write_chunks).
constexpr int kDeflateLevel = 4;

/// HDF5's shuffle filter (H5Zshuffle.c): byte j of element i goes to position j n + i, n = bytes / element_bytes
/// (bytes beyond n whole elements stay at the end); unchanged for 1-byte elements or fewer than two elements.
void shuffle(const unsigned char* src, std::size_t bytes, std::size_t element_bytes, unsigned char* dst) {
  const std::size_t n = element_bytes > 0 ? bytes / element_bytes : 0;
  if (element_bytes <= 1 || n <= 1) {
    std::memcpy(dst, src, bytes);
    return;
  }
  if (element_bytes == 8) {  // doubles and 64-bit integers: the element size known, the loop unrolled
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = 0; j < 8; ++j) dst[j * n + i] = src[8 * i + j];
  } else {
    for (std::size_t j = 0; j < element_bytes; ++j) {
      unsigned char* out = dst + j * n;
      for (std::size_t i = 0; i < n; ++i) out[i] = src[i * element_bytes + j];
    }
  }
  std::memcpy(dst + n * element_bytes, src + n * element_bytes, bytes - n * element_bytes);
}

}  // namespace

void write_chunks(hid_t ds, const std::string& name, const void* data, std::size_t row_bytes,
                  std::size_t element_bytes, hsize_t first_row, hsize_t rows, hsize_t chunk_rows, int threads) {
  if (rows == 0) return;
  if (chunk_rows == 0 || first_row % chunk_rows != 0)
    throw RunFileError("HDF5: cannot write whole chunks of " + name + " from row " + std::to_string(first_row) +
                       " (chunks of " + std::to_string(chunk_rows) + " rows)");
  const std::size_t chunk_bytes = static_cast<std::size_t>(chunk_rows) * row_bytes;
  const auto chunks = static_cast<std::size_t>((rows + chunk_rows - 1) / chunk_rows);
  std::vector<std::vector<unsigned char>> out(chunks);
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  const auto* bytes = static_cast<const unsigned char*>(data);
  auto work = [&]() noexcept {
    try {
      std::vector<unsigned char> padded, shuffled(chunk_bytes);
      for (std::size_t k = next++; k < chunks; k = next++) {
        const unsigned char* src = bytes + k * chunk_bytes;
        const auto rows_here = static_cast<std::size_t>(std::min<hsize_t>(chunk_rows, rows - k * chunk_rows));
        const std::size_t have = rows_here * row_bytes;
        if (have < chunk_bytes) {  // the last chunk: H5Dwrite fills the rest with the fill value (0), filters it all
          padded.assign(chunk_bytes, 0);
          std::memcpy(padded.data(), src, have);
          src = padded.data();
        }
        shuffle(src, chunk_bytes, element_bytes, shuffled.data());
        uLongf len = compressBound(static_cast<uLong>(chunk_bytes));
        out[k].resize(len);
        if (compress2(out[k].data(), &len, shuffled.data(), static_cast<uLong>(chunk_bytes), kDeflateLevel) != Z_OK) {
          failed = true;
          return;
        }
        out[k].resize(len);
      }
    } catch (...) {  // an allocation failed: reported below, on the caller's thread
      failed = true;
    }
  };
  std::vector<std::thread> helpers;
  const std::size_t want = std::min<std::size_t>(static_cast<std::size_t>(std::max(threads, 1)), chunks) - 1;
  for (std::size_t t = 0; t < want; ++t) {
    try {
      helpers.emplace_back(work);
    } catch (const std::system_error&) {
      break;  // fewer threads: the caller's compresses the rest
    }
  }
  work();
  for (std::thread& t : helpers) t.join();
  if (failed) throw RunFileError("zlib: cannot compress a chunk of " + name);
  Handle space = check(H5Dget_space(ds), "get dataspace of " + name);
  const int rank = H5Sget_simple_extent_ndims(space);
  if (rank < 1) throw RunFileError("HDF5: cannot get the rank of " + name);
  std::vector<hsize_t> offset(static_cast<std::size_t>(rank), 0);
  for (std::size_t k = 0; k < chunks; ++k) {
    offset[0] = first_row + k * chunk_rows;
    check(H5Dwrite_chunk(ds, H5P_DEFAULT, 0, offset.data(), out[k].size(), out[k].data()), "write a chunk of " + name);
  }
}

void write_dataset(hid_t loc, const std::string& name, hid_t type, const std::vector<hsize_t>& dims,
                   const void* data, const std::string& units, bool compress, int threads) {
  Handle space = check(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), "create dataspace for " + name);
  Handle dcpl = check(H5Pcreate(H5P_DATASET_CREATE), "create property list");
  const hsize_t total = std::accumulate(dims.begin(), dims.end(), hsize_t{1}, std::multiplies<>());
  const bool chunked = compress && !dims.empty() && total >= 4096 && dims[0] > 0;
  const hsize_t row = chunked ? total / dims[0] : 0;
  std::vector<hsize_t> chunk = dims;
  if (chunked) {
    chunk[0] = std::max<hsize_t>(1, std::min<hsize_t>(dims[0], 65536 / std::max<hsize_t>(row, 1)));
    check(H5Pset_chunk(dcpl, static_cast<int>(chunk.size()), chunk.data()), "set chunks of " + name);
    check(H5Pset_shuffle(dcpl), "set shuffle of " + name);
    check(H5Pset_deflate(dcpl, kDeflateLevel), "set deflate of " + name);
  }
  Handle ds = check(H5Dcreate2(loc, name.c_str(), type, space, H5P_DEFAULT, dcpl, H5P_DEFAULT), "create dataset " + name);
  if (chunked) {
    const std::size_t element = H5Tget_size(type);
    write_chunks(ds, name, data, static_cast<std::size_t>(row) * element, element, 0, dims[0], chunk[0], threads);
  } else if (total > 0) {
    check(H5Dwrite(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), "write dataset " + name);
  }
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
                       hsize_t chunk_rows, const std::string& units, int threads)
    : type_(type), row_dims_(std::move(row_dims)), chunk_rows_(std::max<hsize_t>(chunk_rows, 1)), threads_(threads),
      name_(name) {
  std::vector<hsize_t> dims{0}, maxdims{H5S_UNLIMITED}, chunk{chunk_rows_};
  for (const hsize_t d : row_dims_) { dims.push_back(d); maxdims.push_back(d); chunk.push_back(d); }
  Handle space = check(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), maxdims.data()),
                       "create dataspace for " + name);
  Handle dcpl = check(H5Pcreate(H5P_DATASET_CREATE), "create property list");
  check(H5Pset_chunk(dcpl, static_cast<int>(chunk.size()), chunk.data()), "set chunks of " + name);
  check(H5Pset_shuffle(dcpl), "set shuffle of " + name);
  check(H5Pset_deflate(dcpl, kDeflateLevel), "set deflate of " + name);
  ds_ = check(H5Dcreate2(loc, name.c_str(), type, space, H5P_DEFAULT, dcpl, H5P_DEFAULT), "create dataset " + name);
  if (!units.empty()) attr_string(ds_, "units", units);
}

void Appendable::append(const void* data, hsize_t rows) {
  if (rows == 0) return;
  std::vector<hsize_t> dims{rows_ + rows}, start{rows_}, count{rows};
  for (const hsize_t d : row_dims_) { dims.push_back(d); start.push_back(0); count.push_back(d); }
  check(H5Dset_extent(ds_, dims.data()), "extend dataset " + name_);
  if (rows_ % chunk_rows_ == 0) {  // whole chunks from here on: filtered on threads_ threads
    const std::size_t element = H5Tget_size(type_);
    const hsize_t row = std::accumulate(row_dims_.begin(), row_dims_.end(), hsize_t{1}, std::multiplies<>());
    write_chunks(ds_, name_, data, static_cast<std::size_t>(row) * element, element, rows_, rows, chunk_rows_,
                 threads_);
    rows_ += rows;
    return;
  }
  Handle file_space = check(H5Dget_space(ds_), "get dataspace of " + name_);
  check(H5Sselect_hyperslab(file_space, H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr),
        "select rows of " + name_);
  Handle mem_space = check(H5Screate_simple(static_cast<int>(count.size()), count.data(), nullptr),
                           "create memory dataspace for " + name_);
  check(H5Dwrite(ds_, type_, mem_space, file_space, H5P_DEFAULT, data), "append to dataset " + name_);
  rows_ += rows;
}

}  // namespace ssdrag::dem::io::h5

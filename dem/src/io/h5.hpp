#pragma once
/// \file h5.hpp
/// \brief The one thin layer between the HDF5 C API and C++ (internal: HDF5 stays a private dependency).
/// Every failing call becomes a RunFileError naming the operation and the object.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <hdf5.h>

#include "dem/case/case_error.hpp"

namespace ssdrag::dem::io::h5 {

/// Owns one HDF5 identifier and closes it with the matching H5?close.
class Handle {
 public:
  Handle() = default;
  explicit Handle(hid_t id) : id_(id) {}
  ~Handle() { reset(); }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  Handle(Handle&& o) noexcept : id_(o.id_) { o.id_ = -1; }
  Handle& operator=(Handle&& o) noexcept {
    if (this != &o) { reset(); id_ = o.id_; o.id_ = -1; }
    return *this;
  }
  [[nodiscard]] hid_t get() const { return id_; }
  operator hid_t() const { return id_; }  // NOLINT: handles are passed straight to the C API
  void reset();

 private:
  hid_t id_ = -1;
};

/// Silences HDF5's own error printing (errors are reported through exceptions).
void quiet();

/// Throws RunFileError("cannot WHAT") if id < 0; returns a Handle otherwise.
Handle check(hid_t id, const std::string& what);
void check(herr_t status, const std::string& what);

Handle create_file(const std::string& path);
Handle open_file(const std::string& path, bool writable);
Handle create_group(hid_t loc, const std::string& name);

void attr_string(hid_t loc, const std::string& name, const std::string& value);
void attr_double(hid_t loc, const std::string& name, double value);
void attr_u64(hid_t loc, const std::string& name, std::uint64_t value);
void attr_i64(hid_t loc, const std::string& name, std::int64_t value);

/// A whole dataset of `type` (a native type such as H5T_NATIVE_DOUBLE) with shape `dims`, optionally
/// chunked and compressed (deflate with shuffle) when large, with a `units` attribute if given. The chunks are
/// compressed on `threads` threads (write_chunks).
void write_dataset(hid_t loc, const std::string& name, hid_t type, const std::vector<hsize_t>& dims,
                   const void* data, const std::string& units = "", bool compress = true, int threads = 1);
/// A scalar dataset.
void write_scalar(hid_t loc, const std::string& name, hid_t type, const void* value, const std::string& units = "");

/// Rows [first_row, first_row + rows) of dataset `ds` (chunked along its first dimension only, chunk_rows rows
/// per chunk, first_row a multiple of it; filters shuffle then deflate level 4, as write_dataset and Appendable
/// set them) from `data` (row-major, row_bytes bytes per row): each chunk is filtered here, as H5Dwrite would
/// filter it (the last one padded with the fill value 0), on `threads` threads, and the chunks are stored in
/// order with H5Dwrite_chunk. Why: deflate is the costliest part of writing a run file (~0.3-0.4 s of a
/// paper case's run, at its end, with nothing else left to do), and HDF5 itself filters on the calling
/// thread only.
void write_chunks(hid_t ds, const std::string& name, const void* data, std::size_t row_bytes,
                  std::size_t element_bytes, hsize_t first_row, hsize_t rows, hsize_t chunk_rows, int threads);

/// A dataset that grows along its first dimension: chunked, unlimited, deflate-compressed; rows are appended
/// (chunks compressed on `threads` threads while the appends start at chunk boundaries).
class Appendable {
 public:
  Appendable(hid_t loc, const std::string& name, hid_t type, std::vector<hsize_t> row_dims, hsize_t chunk_rows,
             const std::string& units, int threads = 1);
  /// Appends `rows` rows from `data` (rows x prod(row_dims) values of the dataset's type).
  void append(const void* data, hsize_t rows);
  [[nodiscard]] hid_t id() const { return ds_.get(); }

 private:
  Handle ds_;
  hid_t type_;
  std::vector<hsize_t> row_dims_;
  hsize_t rows_ = 0, chunk_rows_ = 1;
  int threads_ = 1;
  std::string name_;
};

}  // namespace ssdrag::dem::io::h5

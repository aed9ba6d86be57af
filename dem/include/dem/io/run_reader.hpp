#pragma once
/// \file run_reader.hpp
/// \brief Reading run files back (tests, `ssdrag-dem info`, later the averaging and calibration tools).
/// Any numeric dataset can be read as doubles or unsigned integers (HDF5 converts).
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "dem/case/case_error.hpp"

namespace ssdrag::dem::io {

class RunReader {
 public:
  /// Opens read-only; RunFileError if the file is missing or not HDF5.
  explicit RunReader(const std::string& path);
  ~RunReader();
  RunReader(const RunReader&) = delete;
  RunReader& operator=(const RunReader&) = delete;

  /// True if the object (group or dataset, absolute path such as "/force/big") exists.
  [[nodiscard]] bool has(const std::string& object) const;
  /// Shape of a dataset ({} for a scalar).
  [[nodiscard]] std::vector<std::size_t> dims(const std::string& dataset) const;
  /// All values, row-major, converted to double / uint64.
  [[nodiscard]] std::vector<double> doubles(const std::string& dataset) const;
  [[nodiscard]] std::vector<std::uint64_t> u64s(const std::string& dataset) const;
  /// The raw bytes of a dataset in its stored type (for bit-for-bit comparisons).
  [[nodiscard]] std::vector<unsigned char> raw(const std::string& dataset) const;
  /// Attributes of an object ("/" for the root).
  [[nodiscard]] std::string string_attribute(const std::string& object, const std::string& name) const;
  [[nodiscard]] double double_attribute(const std::string& object, const std::string& name) const;
  /// Names of the members of a group, in HDF5's name order (snapshots: "0", "1", ... sorted numerically).
  [[nodiscard]] std::vector<std::string> members(const std::string& group) const;
  /// Every dataset below `group` (absolute paths), recursively, sorted.
  [[nodiscard]] std::vector<std::string> datasets(const std::string& group = "/") const;

 private:
  std::int64_t file_ = -1;
  std::string path_;
};

}  // namespace ssdrag::dem::io

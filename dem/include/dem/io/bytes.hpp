#pragma once
/// \file bytes.hpp
/// \brief Byte buffers for checkpoints and spool files, and atomic whole-file writes.
///
/// Values are stored in the machine's native representation (checkpoints are for resuming on the same kind of
/// machine, not for archiving); the run file (HDF5) is the portable output.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "dem/case/case_error.hpp"

namespace ssdrag::dem::io {

/// 64-bit FNV-1a hash (checksums of checkpoints, identity of a case text).
[[nodiscard]] std::uint64_t fnv1a64(const void* data, std::size_t size, std::uint64_t h = 0xcbf29ce484222325ULL);
[[nodiscard]] inline std::uint64_t fnv1a64(std::string_view s) { return fnv1a64(s.data(), s.size()); }

class ByteWriter {
 public:
  template <class T>
  void put(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    const auto* p = reinterpret_cast<const std::byte*>(&v);
    buf_.insert(buf_.end(), p, p + sizeof(T));
  }
  template <class T>
  void put_vector(const std::vector<T>& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    put<std::uint64_t>(v.size());
    const auto* p = reinterpret_cast<const std::byte*>(v.data());
    buf_.insert(buf_.end(), p, p + v.size() * sizeof(T));
  }
  void put_string(std::string_view s) {
    put<std::uint64_t>(s.size());
    const auto* p = reinterpret_cast<const std::byte*>(s.data());
    buf_.insert(buf_.end(), p, p + s.size());
  }
  /// Room for n more bytes: a checkpoint (~20 MB for the paper's d_b = 5 d_s case) then grows in one
  /// allocation instead of ~25 doublings that copy it and touch fresh pages each time.
  void reserve_more(std::size_t n) { buf_.reserve(buf_.size() + n); }
  template <class T>
  [[nodiscard]] static std::size_t size_of_vector(const std::vector<T>& v) {
    return sizeof(std::uint64_t) + v.size() * sizeof(T);
  }
  [[nodiscard]] const std::vector<std::byte>& bytes() const { return buf_; }
  [[nodiscard]] std::vector<std::byte>& bytes() { return buf_; }

 private:
  std::vector<std::byte> buf_;
};

/// Reads what ByteWriter wrote; throws RunFileError (naming `what`) when the data ends early.
class ByteReader {
 public:
  ByteReader(const std::byte* data, std::size_t size, std::string what) : p_(data), end_(data + size), what_(std::move(what)) {}
  template <class T>
  T get() {
    static_assert(std::is_trivially_copyable_v<T>);
    need(sizeof(T));
    T v;
    std::memcpy(&v, p_, sizeof(T));
    p_ += sizeof(T);
    return v;
  }
  template <class T>
  std::vector<T> get_vector() {
    const auto n = get<std::uint64_t>();
    if (n > static_cast<std::uint64_t>(end_ - p_) / sizeof(T)) fail();
    std::vector<T> v(static_cast<std::size_t>(n));
    std::memcpy(v.data(), p_, v.size() * sizeof(T));
    p_ += v.size() * sizeof(T);
    return v;
  }
  std::string get_string() {
    const auto n = get<std::uint64_t>();
    need(static_cast<std::size_t>(n));
    std::string s(reinterpret_cast<const char*>(p_), static_cast<std::size_t>(n));
    p_ += n;
    return s;
  }
  [[nodiscard]] std::size_t remaining() const { return static_cast<std::size_t>(end_ - p_); }

 private:
  void need(std::size_t n) const {
    if (static_cast<std::size_t>(end_ - p_) < n) fail();
  }
  [[noreturn]] void fail() const { throw RunFileError(what_ + ": truncated or corrupt data"); }
  const std::byte* p_;
  const std::byte* end_;
  std::string what_;
};

/// Writes a whole file atomically (ssdrag::detail::write_file_atomically: a temporary beside PATH is written
/// and fsync'ed, renamed to PATH, and the directory fsync'ed), so PATH holds either the old or the new content
/// after a crash at any moment. RunFileError naming PATH and the system's reason; no temporary is left.
void write_file_atomically(const std::string& path, const std::vector<std::byte>& bytes);
/// Reads a whole file; RunFileError if it cannot.
[[nodiscard]] std::vector<std::byte> read_whole_file(const std::string& path);

}  // namespace ssdrag::dem::io

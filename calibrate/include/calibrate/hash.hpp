#pragma once
/// \file hash.hpp
/// \brief SHA-256 (FIPS 180-4), used to identify the case text of each run in a model's provenance.
#include <filesystem>
#include <string>
#include <string_view>

namespace ssdrag::calibrate {

/// Lower-case hexadecimal SHA-256 digest of `bytes` (64 characters).
std::string sha256_hex(std::string_view bytes);
/// SHA-256 of a file's bytes; throws DataError if it cannot be read.
std::string sha256_file_hex(const std::filesystem::path& path);

}  // namespace ssdrag::calibrate

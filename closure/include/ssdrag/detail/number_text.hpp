#pragma once
/// \file number_text.hpp
/// \brief Numbers as the shortest text that reads back as them, in the two spellings the programs use.
///
/// Internal, not part of the documented API (in the closure library's headers because dem and calibrate both
/// use it, as atomic_file.hpp).
#include <charconv>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace ssdrag::detail {

/// The shortest text that reads back as v, as std::to_chars writes it (0.04, 2.5e-07, 1e-04): files and
/// machine-read text (XDMF times, the material descriptions runs are compared by).
inline std::string shortest_round_trip(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

/// The fewest %g digits, from 6 to 17, that read back as v (0.7, 0.0001, 1e-07): messages that show a value
/// as a user typed it.
inline std::string shortest_g(double v) {
  char buf[40];
  for (int digits = 6; digits <= 17; ++digits) {
    std::snprintf(buf, sizeof buf, "%.*g", digits, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  return buf;
}

}  // namespace ssdrag::detail

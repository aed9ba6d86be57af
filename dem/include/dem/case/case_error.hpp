#pragma once
/// \file case_error.hpp
/// \brief The exception thrown for every problem with a case file: its message names the file, the key (as a
/// dotted path such as `stream.solid_fraction`), the value and what is allowed.
#include "ssdrag/error.hpp"

namespace ssdrag::dem {

/// A case file cannot be read, does not follow the case-file format, or asks for something the DEM refuses
/// (a time step too large for the contact time, a solid fraction the stream placement cannot reach, ...).
class CaseError : public ssdrag::Error {
 public:
  using ssdrag::Error::Error;
};

/// A run file, spool file or checkpoint cannot be written or read, or does not belong to the case.
class RunFileError : public ssdrag::Error {
 public:
  using ssdrag::Error::Error;
};

}  // namespace ssdrag::dem

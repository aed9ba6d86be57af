#pragma once
/// \file error.hpp
/// \brief Exceptions of the calibration library. All derive from ssdrag::Error, so a caller that catches
/// the closure's base catches these too.
#include "ssdrag/error.hpp"

namespace ssdrag::calibrate {

/// A run file cannot be read, or its content is unusable (no steady windows, NaN or non-positive omega,
/// mismatched materials). The message names the file and, where it applies, the point (edge index and Delta*).
class DataError : public ssdrag::Error {
 public:
  using ssdrag::Error::Error;
};

/// A fit spec (TOML) or a command-line option is wrong; the message names the key and the value.
class SpecError : public ssdrag::Error {
 public:
  using ssdrag::Error::Error;
};

/// A fit cannot be done (too few points for the form's parameters, every optimiser failed).
class FitError : public ssdrag::Error {
 public:
  using ssdrag::Error::Error;
};

/// An output cannot be written (its directory cannot be made, a write or rename fails: the message names the
/// final path and the system's reason), or it would overwrite an input or another output (naming both).
class OutputError : public ssdrag::Error {
 public:
  using ssdrag::Error::Error;
};

}  // namespace ssdrag::calibrate

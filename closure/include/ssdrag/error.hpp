#pragma once
/// \file error.hpp
/// \brief The exceptions of the ssdrag libraries: one base, one type per kind of failure.
///
/// The C API maps each type to a status code (see ssdrag.h); messages name the quantity, the value and the
/// allowed range, or the file and key.
#include <stdexcept>
#include <string>

namespace ssdrag {

/// Base of every ssdrag exception.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A physical input is NaN, negative or impossible (alpha_s + alpha_b >= 1, d <= 0, e outside [0, 1], ...).
class InvalidArgument : public Error {
 public:
  using Error::Error;
};

/// A point lies outside a correction model's validity box and the model is in strict mode.
class OutOfValidity : public Error {
 public:
  using Error::Error;
};

/// A model file cannot be read or does not follow the model-file format; the message names file and key.
class ModelFileError : public Error {
 public:
  using Error::Error;
};

/// A name (correction form, radial distribution function) is not registered; the message lists valid names.
class UnknownName : public Error {
 public:
  using Error::Error;
};

}  // namespace ssdrag

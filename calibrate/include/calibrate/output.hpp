#pragma once
/// \file output.hpp
/// \brief The files ssdrag-calibrate writes: checked before any work (none may be an input, none may be another
/// output, each must be writable), and the model file written atomically with the system's reason on failure.
///
/// Directories: an output's missing parent directories are created when it is written (-o, --report,
/// --models-dir, report --out, synthetic -o alike); the check before the work only makes sure they can be: the
/// nearest existing ancestor is a directory the process may write to.
#include <filesystem>
#include <string>
#include <vector>

#include "ssdrag/correction.hpp"

namespace ssdrag::calibrate {

/// A path the program reads or writes, with what named it (for messages), e.g. {"m.toml", "-o"} or
/// {"runs/r5.h5", "run file"}.
struct NamedPath {
  std::filesystem::path path;
  std::string what;
  bool directory = false;  ///< an output directory (the report's), not a file
};

/// True when a and b are the same file: std::filesystem::equivalent when both exist (hard and symbolic links
/// included), else their weakly_canonical forms compared.
bool same_file(const std::filesystem::path& a, const std::filesystem::path& b);

/// Throws OutputError, naming both paths, when an output is the same file as an input or as an output of
/// another option; and when an output cannot be written: it is a directory (a file output) or a file (a
/// directory output), a device, FIFO or an existing file its user may not write (output_target), or the nearest
/// existing ancestor of its directory is not a directory or not writable.
void check_outputs(const std::vector<NamedPath>& outputs, const std::vector<NamedPath>& inputs);

/// Writes `model` (ssdrag::format_model) to `path`, creating missing parent directories: into a temporary file
/// beside it, flushed to disk, then renamed into place, so `path` is either the old file or the whole new one.
/// Throws OutputError naming `path` and the system's reason; no temporary file is left behind.
void write_model_file(const CorrectionModel& model, const std::filesystem::path& path);

/// Removes `path` if it is a model file that ssdrag-calibrate wrote (its first line is format_model's header,
/// "# ssdrag correction model (written by ssdrag VERSION)") and
/// returns true; leaves anything else alone (no file, another file) and returns false. Throws OutputError
/// naming `path` when such a file cannot be removed.
bool remove_earlier_model_file(const std::filesystem::path& path);

}  // namespace ssdrag::calibrate

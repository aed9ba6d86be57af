#pragma once
/// \file atomic_file.hpp
/// \brief The one atomic whole-file writer of the ssdrag programs (model files, checkpoints, snapshots).
///
/// Internal, not part of the documented API: it lives in the closure library because dem and calibrate both
/// link it. POSIX only (open, write, fsync, rename).
#include <concepts>
#include <cstddef>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>

#include "ssdrag/error.hpp"

namespace ssdrag::detail {

/// Where a file written to `path` goes, and whether it may: a write replaces what is there by a rename, which
/// would replace a symbolic link by a file and a device (/dev/null) or FIFO by a regular file. So an existing
/// link is followed to its end (the new file takes the target's place and the link keeps pointing at it; a
/// dangling link's target is created); a path that is, or leads to, anything but a regular file or nothing is
/// refused: `refusal` then says why ("is a character device, not a file"), else it is empty. So is an existing
/// file its user may not write (access(W_OK) fails with EACCES): the rename in a writable directory would
/// replace it all the same ("is not writable: Permission denied: it would be replaced; ...").
struct OutputTarget {
  std::filesystem::path path;  ///< where to write (`path` itself unless it is a link)
  std::string refusal;         ///< why not, or empty
  bool not_writable = false;   ///< the refusal is the one of a file its user may not write (callers add hints)
};
[[nodiscard]] OutputTarget output_target(const std::filesystem::path& path);

/// \brief Writes `bytes` to `path` so that `path` holds either its old or its new content after a crash.
///
/// A temporary file in the same directory (PATH.tmp.PID, so two processes do not share one) is written,
/// fsync'ed and renamed over `path`; the directory is then fsync'ed (best effort) to make the rename durable.
/// After a successful write, temporaries of `path` left by writers that died mid-write (PATH.tmp.PID of a
/// process that no longer exists on this machine) are removed; a live one's is kept. A link at `path` is
/// written through, and a device, FIFO, socket or directory there, or a file its user may not write, is refused
/// (output_target).
/// \param what  what the file is, for the message ("model file", "file")
/// \return empty on success; otherwise why it failed, naming `path`, the step, the temporary and the OS reason
///         (strerror), e.g. "cannot write model file 'm.toml': cannot create the temporary file
///         'm.toml.tmp.42': Not a directory". The temporary is removed on every failure.
[[nodiscard]] std::string write_file_atomically_or_say_why(const std::filesystem::path& path,
                                                           std::span<const std::byte> bytes,
                                                           std::string_view what = "file");

/// The temporary a writer of `path` writes first: PATH.tmp.PID in the same directory (so the rename cannot cross
/// file systems and two processes do not share one; the name write_file_atomically_or_say_why cleans up after
/// dead writers by). For writers that cannot hand over bytes (an HDF5 file): write it, then
/// rename_into_place_or_say_why.
[[nodiscard]] std::filesystem::path temporary_path_for(const std::filesystem::path& path);

/// The last step of write_file_atomically_or_say_why, on its own so that its failure can be tested: renames the
/// written temporary `tmp` over `path` (output_target(requested).path). On failure the temporary is removed and
/// the reason returned, naming `requested`, the temporary, `path` and the OS reason, e.g. "cannot write file
/// 'f.txt': renaming the temporary file 'f.txt.tmp.42' onto 'f.txt': Is a directory"; empty on success.
[[nodiscard]] std::string rename_into_place_or_say_why(const std::filesystem::path& tmp,
                                                       const std::filesystem::path& path,
                                                       const std::filesystem::path& requested,
                                                       std::string_view what = "file");

/// fsync of the directory holding `path`, which makes a rename into it durable (best effort: silent where a
/// file system does not allow opening directories).
void sync_directory_of(const std::filesystem::path& path);

/// write_file_atomically_or_say_why that throws `ErrorType` (each caller keeps its own error type:
/// ModelFileError, calibrate::OutputError, dem's RunFileError) with the reason as the message.
template <class ErrorType = ModelFileError>
  requires std::derived_from<ErrorType, Error>
void write_file_atomically(const std::filesystem::path& path, std::span<const std::byte> bytes,
                           std::string_view what = "file") {
  if (std::string why = write_file_atomically_or_say_why(path, bytes, what); !why.empty()) throw ErrorType(why);
}

/// Text form of write_file_atomically (model files).
template <class ErrorType = ModelFileError>
  requires std::derived_from<ErrorType, Error>
void write_file_atomically(const std::filesystem::path& path, std::string_view text, std::string_view what = "file") {
  write_file_atomically<ErrorType>(path, std::as_bytes(std::span(text.data(), text.size())), what);
}

}  // namespace ssdrag::detail

#include "calibrate/output.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>

#include "calibrate/error.hpp"
#include "ssdrag/detail/atomic_file.hpp"
#include "ssdrag/model_file.hpp"

namespace ssdrag::calibrate {
namespace fs = std::filesystem;
namespace {

std::string quoted(const fs::path& p) {
  std::string s(1, '\'');
  s += p.string();
  s += '\'';
  return s;
}

fs::path resolved(const fs::path& p) {
  std::error_code ec;
  fs::path r = fs::weakly_canonical(p, ec);
  if (ec) r = fs::absolute(p, ec).lexically_normal();
  return r;
}

/// The output's directory exists and is writable, or can be created: its nearest existing ancestor is.
void check_writable(const NamedPath& o) {
  const std::string name = o.what + " " + quoted(o.path);
  std::error_code ec;
  const fs::file_status st = fs::status(o.path, ec);
  if (fs::exists(st)) {
    if (o.directory && !fs::is_directory(st)) throw OutputError(name + ": exists and is not a directory");
    if (!o.directory && fs::is_directory(st)) throw OutputError(name + ": is a directory, not a file");
  }
  // a device or FIFO (or a link to one), or a file its user may not write, which the final rename would
  // replace: refused before the fit too
  if (!o.directory) {
    if (const auto t = ssdrag::detail::output_target(o.path); !t.refusal.empty()) {
      throw OutputError(name + ": " + t.refusal);
    }
  }
  // where a file output really goes: a link's target (created there, so checked there)
  const fs::path where = o.directory ? o.path : ssdrag::detail::output_target(o.path).path;
  fs::path dir = o.directory ? where : where.parent_path();
  if (dir.empty()) dir = ".";
  fs::path existing = fs::absolute(dir, ec).lexically_normal();
  while (!fs::exists(existing, ec) && existing.has_relative_path()) existing = existing.parent_path();
  if (!fs::is_directory(existing, ec)) {
    throw OutputError(name + ": cannot create the directory " + quoted(dir) + ": " + quoted(existing) +
                      " is not a directory");
  }
  if (::access(existing.c_str(), W_OK | X_OK) != 0) {
    const int err = errno;
    throw OutputError(name + ": cannot write into " + quoted(existing) + ": " + std::strerror(err));
  }
}

}  // namespace

bool same_file(const fs::path& a, const fs::path& b) {
  std::error_code ea, eb, ec;
  if (fs::exists(a, ea) && fs::exists(b, eb)) {
    const bool same = fs::equivalent(a, b, ec);
    if (!ec) return same;
  }
  return resolved(a) == resolved(b);
}

void check_outputs(const std::vector<NamedPath>& outputs, const std::vector<NamedPath>& inputs) {
  for (std::size_t k = 0; k < outputs.size(); ++k) {
    const NamedPath& o = outputs[k];
    for (const NamedPath& in : inputs) {
      if (same_file(o.path, in.path)) {
        throw OutputError(o.what + " " + quoted(o.path) + " is the " + in.what + " " + quoted(in.path) +
                          ": refusing to overwrite an input (choose another output path)");
      }
    }
    // Outputs of one option (a report's files) are distinct by construction; across options the later would
    // silently replace the earlier (e.g. -o models/filtered.toml with --models-dir models).
    for (std::size_t j = 0; j < k; ++j) {
      // Two output directories may be one (--report D --models-dir D): their files are compared one by one.
      if (o.directory && outputs[j].directory) continue;
      if (outputs[j].what != o.what && same_file(o.path, outputs[j].path)) {
        throw OutputError(o.what + " " + quoted(o.path) + " is also written as " + outputs[j].what + " " +
                          quoted(outputs[j].path) + ": one would replace the other (choose another output path)");
      }
    }
    check_writable(o);
  }
}

void write_model_file(const CorrectionModel& model, const fs::path& path) {
  // the directory of a link's target, which the atomic writer writes through
  if (const fs::path parent = ssdrag::detail::output_target(path).path.parent_path(); !parent.empty()) {
    std::error_code ec;
    fs::create_directories(parent, ec);
    if (ec) {
      throw OutputError("cannot write model file " + quoted(path) + ": cannot create the directory " +
                        quoted(parent) + ": " + ec.message());
    }
  }
  ssdrag::detail::write_file_atomically<OutputError>(path, format_model(model), "model file");
}

bool remove_earlier_model_file(const fs::path& path) {
  std::ifstream in(path);
  std::string first;
  // format_model's first line exactly as it starts: "# ssdrag correction model (written by ssdrag 0.2.0)" (the
  // shipped models' own headers, e.g. "# ssdrag correction model 'dense', shipped ...", are not a fit's output)
  const std::string written_by = std::string(ssdrag::model_file_header) + " (written by ssdrag ";
  if (!in || !std::getline(in, first) || first.rfind(written_by, 0) != 0) return false;
  in.close();
  std::error_code ec;
  if (!fs::remove(path, ec) && ec) {
    throw OutputError("cannot remove the earlier model file " + quoted(path) + ": " + ec.message());
  }
  return true;
}

}  // namespace ssdrag::calibrate

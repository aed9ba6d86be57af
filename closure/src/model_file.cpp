#include "ssdrag/model_file.hpp"

#include <array>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>
#include <vector>
#include <toml++/toml.h>

#include "detail/built_in_models.hpp"
#include "ssdrag/correction_registry.hpp"
#include "ssdrag/detail/atomic_file.hpp"
#include "ssdrag/error.hpp"
#include "ssdrag/version.hpp"

namespace ssdrag {
namespace {

/// Reads one model file; every error names the origin and the dotted key.
class Reader {
 public:
  explicit Reader(std::string_view origin) : origin_(origin) {}

  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw ModelFileError(origin_ + ": key '" + key + "': " + what);
  }

  const toml::table& table(const toml::table& parent, const std::string& key) const {
    const toml::node* n = parent.get(key);
    if (n == nullptr) fail(key, "missing section [" + key + "]");
    if (!n->is_table()) fail(key, "must be a table");
    return *n->as_table();
  }

  void only_keys(const toml::table& t, const std::string& section, std::initializer_list<std::string_view> allowed) const {
    const std::set<std::string_view> ok(allowed);
    for (const auto& [k, v] : t) {
      if (!ok.contains(k.str())) {
        std::string list;
        for (auto a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
        fail(section.empty() ? std::string(k.str()) : section + "." + std::string(k.str()),
             "unknown key; allowed here: " + list);
      }
    }
  }

  static double number(const toml::node& n, bool* ok) {
    if (auto d = n.value_exact<double>()) { *ok = true; return *d; }
    if (auto i = n.value_exact<int64_t>()) { *ok = true; return static_cast<double>(*i); }
    *ok = false;
    return 0.0;
  }

  double number(const toml::table& t, const std::string& section, const std::string& key) const {
    const std::string full = section + "." + key;
    const toml::node* n = t.get(key);
    if (n == nullptr) fail(full, "missing");
    bool ok = false;
    const double v = number(*n, &ok);
    if (!ok) fail(full, "must be a number");
    return v;
  }

  std::string string(const toml::table& t, const std::string& section, const std::string& key, bool required) const {
    const std::string full = section + "." + key;
    const toml::node* n = t.get(key);
    if (n == nullptr) {
      if (required) fail(full, "missing");
      return {};
    }
    if (!n->is_string()) fail(full, "must be a string");
    return std::string(*n->value<std::string>());
  }

  std::vector<double> numbers(const toml::node& n, const std::string& full) const {
    const toml::array* a = n.as_array();
    if (a == nullptr) fail(full, "must be an array of numbers");
    std::vector<double> out;
    for (std::size_t i = 0; i < a->size(); ++i) {
      bool ok = false;
      out.push_back(number(*a->get(i), &ok));
      if (!ok) fail(full, "entry " + std::to_string(i + 1) + " of " + std::to_string(a->size()) + " is not a number");
    }
    return out;
  }

  /// A validity interval [lo, hi], lo <= hi (equal for a fit on one size ratio or one cell size), both ends in
  /// the coordinate's physical range: `in_range` tests a value, `range` says it in the message.
  template <class InRange>
  std::array<double, 2> interval(const toml::table& t, const std::string& key, InRange in_range,
                                 const char* range) const {
    const std::string full = "validity." + key;
    const toml::node* n = t.get(key);
    if (n == nullptr) fail(full, "missing");
    const std::vector<double> v = numbers(*n, full);
    if (v.size() != 2) fail(full, "must be [lo, hi], got " + std::to_string(v.size()) + " numbers");
    for (std::size_t i = 0; i < 2; ++i) {
      if (in_range(v[i])) continue;
      std::ostringstream msg;
      msg.precision(15);
      msg << (i == 0 ? "lo" : "hi") << " = " << v[i] << " is out of range; allowed: " << range;
      fail(full, msg.str());
    }
    if (!(v[0] <= v[1])) fail(full, "must be [lo, hi] with lo <= hi");
    return {v[0], v[1]};
  }

 private:
  std::string origin_;
};

}  // namespace

CorrectionModel parse_model(std::string_view toml_text, std::string_view origin) {
  const Reader r(origin);
  toml::table root;
  try {
    root = toml::parse(toml_text, std::string(origin));
  } catch (const toml::parse_error& e) {
    std::ostringstream msg;
    msg << origin << ":" << e.source().begin.line << ":" << e.source().begin.column << ": not valid TOML: "
        << e.description();
    throw ModelFileError(msg.str());
  }
  r.only_keys(root, "", {"model", "validity", "coverage", "provenance"});

  const toml::table& model = r.table(root, "model");
  r.only_keys(model, "model", {"form", "parameters", "parameter_names", "covariance"});
  const std::string form_name = r.string(model, "model", "form", true);
  const CorrectionForm* form = nullptr;
  try {
    form = &correction_form(form_name);
  } catch (const UnknownName& e) {
    r.fail("model.form", e.what());
  }
  const toml::node* pnode = model.get("parameters");
  if (pnode == nullptr) r.fail("model.parameters", "missing");
  std::vector<double> theta = r.numbers(*pnode, "model.parameters");
  if (theta.size() != form->parameter_count()) {
    r.fail("model.parameters", "form '" + form_name + "' takes " + std::to_string(form->parameter_count()) +
                                   " parameters, got " + std::to_string(theta.size()));
  }
  if (const toml::node* names = model.get("parameter_names")) {
    const toml::array* a = names->as_array();
    if (a == nullptr) r.fail("model.parameter_names", "must be an array of strings");
    if (a->size() != form->parameter_count())
      r.fail("model.parameter_names", "must list the form's " + std::to_string(form->parameter_count()) + " names");
    for (std::size_t i = 0; i < a->size(); ++i) {
      const auto s = a->get(i)->value<std::string>();
      if (!s || *s != form->parameter_names()[i])
        r.fail("model.parameter_names", "entry " + std::to_string(i + 1) + " of " + std::to_string(a->size()) +
                                            " must be '" +
                                            std::string(form->parameter_names()[i]) + "'");
    }
  }
  // The form's bounds: outside them omega can be 0, negative or NaN (lambda = 0 in exp_plateau).
  try {
    check_parameters(*form, theta);
  } catch (const InvalidArgument& e) {
    r.fail("model.parameters", e.what());
  }
  std::vector<double> covariance;
  if (const toml::node* cov = model.get("covariance")) {
    const toml::array* rows = cov->as_array();
    const std::size_t k = form->parameter_count();
    if (rows == nullptr || rows->size() != k) r.fail("model.covariance", "must be " + std::to_string(k) + " rows");
    for (std::size_t i = 0; i < k; ++i) {
      const std::vector<double> row = r.numbers(*rows->get(i), "model.covariance");
      if (row.size() != k) {
        r.fail("model.covariance", "row " + std::to_string(i + 1) + " of " + std::to_string(k) + " must have " +
                                       std::to_string(k) + " numbers");
      }
      covariance.insert(covariance.end(), row.begin(), row.end());
    }
  }

  const toml::table& val = r.table(root, "validity");
  r.only_keys(val, "validity", {"delta_star", "ratio", "alpha_s"});
  ValidityBox box;
  // Physical ranges, those of the points a fit can have (ssdrag-calibrate's data points obey the same).
  // Delta* > 0: the check that omega stays positive below Delta* = 1 (CorrectionModel's constructor) needs the
  // box's lower end (format_model refuses to write a box from 0, the default ValidityBox's open end).
  box.delta_star = r.interval(val, "delta_star", [](double v) { return v > 0.0 && std::isfinite(v); },
                              "finite, > 0 (Delta* = Delta / (d_s + d_b))");
  box.ratio = r.interval(val, "ratio", [](double v) { return v >= 1.0 && std::isfinite(v); },
                         "finite, >= 1 (r = d_b / d_s)");
  // alpha_s up to 1 (the default ValidityBox's open end; a cell has alpha_s < 1 anyway)
  box.alpha_s = r.interval(val, "alpha_s", [](double v) { return v >= 0.0 && v <= 1.0; },
                           "[0, 1] (a volume fraction)");

  std::optional<Coverage> coverage;
  if (root.get("coverage") != nullptr) {
    const toml::table& cov = r.table(root, "coverage");
    r.only_keys(cov, "coverage", {"delta_star", "alpha_s_min", "alpha_s_max", "ratio_min", "ratio_max"});
    auto array = [&](const char* key) {
      const std::string full = std::string("coverage.") + key;
      const toml::node* n = cov.get(key);
      if (n == nullptr) r.fail(full, "missing (a [coverage] needs delta_star, alpha_s_min, alpha_s_max, ratio_min, ratio_max)");
      return r.numbers(*n, full);
    };
    coverage = Coverage{array("delta_star"), array("alpha_s_min"), array("alpha_s_max"), array("ratio_min"),
                        array("ratio_max")};
  }

  const toml::table& prov = r.table(root, "provenance");
  r.only_keys(prov, "provenance", {"campaign", "software_version", "residual", "created", "note", "runs", "materials",
                                   "points", "reduced_chi2", "cv_leave_one_run_out", "cv_leave_one_ratio_out"});
  Provenance p;
  p.campaign = r.string(prov, "provenance", "campaign", true);
  p.software_version = r.string(prov, "provenance", "software_version", true);
  p.residual = r.number(prov, "provenance", "residual");
  p.created = r.string(prov, "provenance", "created", false);
  p.note = r.string(prov, "provenance", "note", false);
  auto optional_number = [&](const char* key, std::optional<double>& out) {
    if (prov.get(key) == nullptr) return;
    out = r.number(prov, "provenance", key);
    if (!(*out >= 0.0) || !std::isfinite(*out)) r.fail(std::string("provenance.") + key, "must be finite and >= 0");
  };
  optional_number("reduced_chi2", p.reduced_chi2);
  optional_number("cv_leave_one_run_out", p.cv_leave_one_run_out);
  optional_number("cv_leave_one_ratio_out", p.cv_leave_one_ratio_out);
  if (const toml::node* n = prov.get("points")) {
    const auto v = n->value_exact<int64_t>();
    if (!v || *v < 0) r.fail("provenance.points", "must be an integer >= 0");
    p.points = static_cast<std::size_t>(*v);
  }
  auto optional_strings = [&](const char* key, std::vector<std::string>& out) {
    const toml::node* n = prov.get(key);
    if (n == nullptr) return;
    const std::string full = std::string("provenance.") + key;
    const toml::array* a = n->as_array();
    if (a == nullptr) r.fail(full, "must be an array of strings");
    for (std::size_t i = 0; i < a->size(); ++i) {
      const auto s = a->get(i)->value<std::string>();
      if (!s) r.fail(full, "entry " + std::to_string(i + 1) + " of " + std::to_string(a->size()) + " is not a string");
      out.push_back(*s);
    }
  };
  optional_strings("runs", p.runs);
  optional_strings("materials", p.materials);
  try {
    return CorrectionModel(*form, std::move(theta), box, std::move(p), std::move(covariance), std::move(coverage));
  } catch (const InvalidArgument& e) {
    throw ModelFileError(std::string(origin) + ": " + e.what());
  }
}

CorrectionModel load_model(const std::filesystem::path& path) {
  // An ifstream opens a directory and reads nothing: the error would be about a missing [model].
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw ModelFileError(path.string() + ": cannot open model file: is a directory");
  }
  errno = 0;
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    const int why = errno;
    throw ModelFileError(path.string() + ": cannot open model file" +
                         (why != 0 ? ": " + std::string(std::strerror(why)) : std::string{}));
  }
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw ModelFileError(path.string() + ": cannot read model file");
  return parse_model(text.str(), path.string());
}

std::string format_model(const CorrectionModel& model) {
  const CorrectionForm& form = model.form();
  // What load_model would refuse is not written: a box from Delta* = 0 (ValidityBox's default) was never
  // checked for omega > 0 below Delta* = 1, and a file of it would pass as checked.
  if (!(model.validity().delta_star[0] > 0.0)) {
    throw ModelFileError("cannot write a model whose validity box starts at delta_star = " +
                         std::to_string(model.validity().delta_star[0]) +
                         ": a model file needs delta_star > 0 (set ValidityBox::delta_star to the range the model "
                         "was fitted on; omega is checked positive on the part of it below 1)");
  }
  toml::array params, names;
  for (double v : model.parameters()) params.push_back(v);
  for (auto n : form.parameter_names()) names.push_back(std::string(n));
  toml::table m{{"form", std::string(form.name())}, {"parameters", params}, {"parameter_names", names}};
  if (!model.covariance().empty()) {
    const std::size_t k = form.parameter_count();
    toml::array rows;
    for (std::size_t i = 0; i < k; ++i) {
      toml::array row;
      for (std::size_t j = 0; j < k; ++j) row.push_back(model.covariance()[i * k + j]);
      rows.push_back(row);
    }
    m.insert("covariance", rows);
  }
  const ValidityBox& b = model.validity();
  toml::table v{{"delta_star", toml::array{b.delta_star[0], b.delta_star[1]}},
                {"ratio", toml::array{b.ratio[0], b.ratio[1]}},
                {"alpha_s", toml::array{b.alpha_s[0], b.alpha_s[1]}}};
  toml::table cv;
  if (const auto& c = model.coverage()) {
    auto array = [](const std::vector<double>& values) {
      toml::array a;
      for (double x : values) a.push_back(x);
      return a;
    };
    cv = toml::table{{"delta_star", array(c->delta_star)},   {"alpha_s_min", array(c->alpha_s_min)},
                     {"alpha_s_max", array(c->alpha_s_max)}, {"ratio_min", array(c->ratio_min)},
                     {"ratio_max", array(c->ratio_max)}};
  }
  const Provenance& p = model.provenance();
  toml::table pr{{"campaign", p.campaign}, {"software_version", p.software_version}, {"residual", p.residual}};
  if (!p.created.empty()) pr.insert("created", p.created);
  if (!p.note.empty()) pr.insert("note", p.note);
  if (!p.runs.empty()) {
    toml::array runs;
    for (const auto& s : p.runs) runs.push_back(s);
    pr.insert("runs", runs);
  }
  if (!p.materials.empty()) {
    toml::array materials;
    for (const auto& s : p.materials) materials.push_back(s);
    pr.insert("materials", materials);
  }
  if (p.points) pr.insert("points", static_cast<int64_t>(*p.points));
  if (p.reduced_chi2) pr.insert("reduced_chi2", *p.reduced_chi2);
  if (p.cv_leave_one_run_out) pr.insert("cv_leave_one_run_out", *p.cv_leave_one_run_out);
  if (p.cv_leave_one_ratio_out) pr.insert("cv_leave_one_ratio_out", *p.cv_leave_one_ratio_out);
  std::ostringstream out;
  out << model_file_header << " (written by ssdrag " << version_string << ")\n";
  out << "# formula: " << form.formula() << "\n\n";
  out << toml::table{{"model", m}} << "\n\n" << toml::table{{"validity", v}} << "\n\n";
  if (model.coverage()) {
    out << "# Where in the box the fit had data: per Delta* node the range of alpha_s and r of its points,\n"
           "# linear in Delta* between nodes (outside it omega is an extrapolation; ssdrag/coverage.hpp).\n"
        << toml::table{{"coverage", cv}} << "\n\n";
  }
  out << toml::table{{"provenance", pr}} << "\n";
  return out.str();
}

void save_model(const CorrectionModel& model, const std::filesystem::path& path) {
  detail::write_file_atomically<ModelFileError>(path, format_model(model), "model file");
}

namespace {

/// The index of the built-in model `name` in the table, or its size when there is none.
std::size_t built_in_index(std::string_view name) {
  const std::span<const detail::BuiltInModel> table = detail::built_in_models();
  std::size_t i = 0;
  while (i < table.size() && table[i].name != name) ++i;
  return i;
}

/// The built-in model at `index` of the table, parsed on first use (once, thread-safe).
const CorrectionModel& parsed_built_in(std::size_t index) {
  const std::span<const detail::BuiltInModel> table = detail::built_in_models();
  static std::vector<std::once_flag> once(table.size());
  static std::vector<std::optional<CorrectionModel>> models(table.size());
  std::call_once(once[index], [&] {
    models[index].emplace(parse_model(table[index].text, "<built-in " + std::string(table[index].name) + " model>"));
  });
  return *models[index];
}

/// The text of a model the build always has (default, dense).
std::string_view built_in_text(std::string_view name) { return detail::built_in_models()[built_in_index(name)].text; }

}  // namespace

const CorrectionModel& default_model() { return parsed_built_in(built_in_index("default")); }

std::string_view default_model_text() { return built_in_text("default"); }

std::string_view dense_model_text() { return built_in_text("dense"); }

std::span<const std::string_view> built_in_model_names() {
  static const std::vector<std::string_view> names = [] {
    std::vector<std::string_view> n;
    for (const detail::BuiltInModel& m : detail::built_in_models()) n.push_back(m.name);
    return n;
  }();
  return names;
}

const CorrectionModel& built_in_model(std::string_view name) {
  if (const std::size_t i = built_in_index(name); i < detail::built_in_models().size()) return parsed_built_in(i);
  std::string valid;
  for (std::string_view n : built_in_model_names()) valid += (valid.empty() ? "" : ", ") + std::string(n);
  throw UnknownName("no built-in model '" + std::string(name) + "' (built in: " + valid + ")");
}

}  // namespace ssdrag

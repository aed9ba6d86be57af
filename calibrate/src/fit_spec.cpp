#include "calibrate/fit_spec.hpp"

#include <fstream>
#include <set>
#include <sstream>

#include <toml++/toml.h>

#include "calibrate/error.hpp"

namespace ssdrag::calibrate {
namespace {

class Reader {
 public:
  explicit Reader(std::string_view origin) : origin_(origin) {}

  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw SpecError(std::string(origin_) + ": key '" + key + "': " + what);
  }

  void check_keys(const toml::table& t, const std::string& where, const std::set<std::string>& allowed) const {
    for (const auto& [k, v] : t) {
      const std::string key(k.str());
      if (allowed.count(key) == 0) {
        std::string valid;
        for (const auto& a : allowed) valid += (valid.empty() ? "" : ", ") + a;
        fail(where.empty() ? key : where + "." + key, "unknown key (valid here: " + valid + ")");
      }
    }
  }

  double number(const toml::node& n, const std::string& key) const {
    if (auto v = n.value<double>()) return *v;
    fail(key, "must be a number");
  }
  std::size_t count(const toml::node& n, const std::string& key) const {
    const auto v = n.value<std::int64_t>();
    if (!v || *v < 0) fail(key, "must be a non-negative integer");
    return static_cast<std::size_t>(*v);
  }
  bool boolean(const toml::node& n, const std::string& key) const {
    if (auto v = n.value<bool>()) return *v;
    fail(key, "must be true or false");
  }
  std::string text(const toml::node& n, const std::string& key) const {
    if (auto v = n.value<std::string>()) return *v;
    fail(key, "must be a string");
  }
  std::vector<std::string> texts(const toml::node& n, const std::string& key) const {
    const auto* a = n.as_array();
    if (a == nullptr) fail(key, "must be an array of strings");
    std::vector<std::string> out;
    for (const auto& e : *a) out.push_back(text(e, key));
    return out;
  }
  std::vector<double> numbers(const toml::node& n, const std::string& key) const {
    const auto* a = n.as_array();
    if (a == nullptr) fail(key, "must be an array of numbers");
    std::vector<double> out;
    for (const auto& e : *a) out.push_back(number(e, key));
    return out;
  }

 private:
  std::string_view origin_;
};

}  // namespace

FitOptions FitSpec::options_for(std::string_view form) const {
  FitOptions o = fit;
  o.bounds.clear();
  const auto it = form_bounds.find(std::string(form));
  if (it != form_bounds.end()) o.bounds = it->second;
  return o;
}

void parse_fit_spec(std::string_view toml_text, std::string_view origin, FitSpec& spec) {
  toml::table root;
  try {
    root = toml::parse(toml_text, origin);
  } catch (const toml::parse_error& e) {
    std::ostringstream os;
    os << origin << ": not valid TOML: " << e.description() << " (line " << e.source().begin.line << ")";
    throw SpecError(os.str());
  }
  const Reader rd(origin);
  rd.check_keys(root, "", {"fit", "bootstrap", "exclude", "provenance"});
  if (const auto* fit = root["fit"].as_table()) {
    rd.check_keys(*fit, "fit",
                  {"forms", "seed", "starts", "global", "local", "global_max_evals", "local_max_evals",
                   "scale_covariance", "rank_by", "cross_validation", "bounds", "xtol_rel", "ftol_rel"});
    for (const auto& [k, v] : *fit) {
      const std::string key = "fit." + std::string(k.str());
      const std::string_view name = k.str();
      if (name == "forms") spec.forms = rd.texts(v, key);
      else if (name == "seed") spec.fit.seed = spec.bootstrap.seed = rd.count(v, key);
      else if (name == "starts") spec.fit.starts = rd.count(v, key);
      else if (name == "global") spec.fit.global_algorithm = rd.text(v, key);
      else if (name == "local") spec.fit.local_algorithm = rd.text(v, key);
      else if (name == "global_max_evals") spec.fit.global_max_evals = rd.count(v, key);
      else if (name == "local_max_evals") spec.fit.local_max_evals = rd.count(v, key);
      else if (name == "xtol_rel") spec.fit.xtol_rel = rd.number(v, key);
      else if (name == "ftol_rel") spec.fit.ftol_rel = rd.number(v, key);
      else if (name == "scale_covariance") spec.fit.scale_covariance = rd.boolean(v, key);
      else if (name == "cross_validation") spec.cross_validation = rd.boolean(v, key);
      else if (name == "rank_by") {
        try {
          spec.rank_by = rank_by_from_string(rd.text(v, key));
        } catch (const SpecError& e) {
          rd.fail(key, e.what());
        }
      } else if (name == "bounds") {
        const auto* bt = v.as_table();
        if (bt == nullptr) rd.fail(key, "must be a table of forms");
        for (const auto& [form, params] : *bt) {
          const std::string fkey = key + "." + std::string(form.str());
          const auto* pt = params.as_table();
          if (pt == nullptr) rd.fail(fkey, "must be a table of parameter = [lo, hi]");
          auto& list = spec.form_bounds[std::string(form.str())];
          for (const auto& [pname, range] : *pt) {
            const std::string pkey = fkey + "." + std::string(pname.str());
            const std::vector<double> r = rd.numbers(range, pkey);
            if (r.size() != 2 || !(r[0] < r[1])) rd.fail(pkey, "must be [lo, hi] with lo < hi");
            list.push_back({std::string(pname.str()), {r[0], r[1]}});
          }
        }
      }
    }
  }
  if (const auto* b = root["bootstrap"].as_table()) {
    rd.check_keys(*b, "bootstrap", {"replicates", "block_length", "level"});
    if (const auto* n = b->get("replicates")) spec.bootstrap.replicates = rd.count(*n, "bootstrap.replicates");
    if (const auto* n = b->get("block_length")) spec.bootstrap.block_length = rd.count(*n, "bootstrap.block_length");
    if (const auto* n = b->get("level")) {
      spec.bootstrap.level = rd.number(*n, "bootstrap.level");
      if (!(spec.bootstrap.level > 0.0 && spec.bootstrap.level < 1.0)) rd.fail("bootstrap.level", "must lie in (0, 1)");
    }
  }
  if (const auto* x = root["exclude"].as_table()) {
    rd.check_keys(*x, "exclude",
                  {"runs", "ratios", "delta_star_min", "delta_star_max", "alpha_s_min", "alpha_s_max",
                   "max_relative_sem", "max_edge_over_stream_width", "min_steady_windows", "require_same_materials",
                   "skip_invalid_points", "sem_floor_relative"});
    ExclusionRules& e = spec.exclude;
    if (const auto* n = x->get("runs")) e.runs = rd.texts(*n, "exclude.runs");
    if (const auto* n = x->get("ratios")) e.ratios = rd.numbers(*n, "exclude.ratios");
    if (const auto* n = x->get("delta_star_min")) e.delta_star_min = rd.number(*n, "exclude.delta_star_min");
    if (const auto* n = x->get("delta_star_max")) e.delta_star_max = rd.number(*n, "exclude.delta_star_max");
    if (const auto* n = x->get("alpha_s_min")) e.alpha_s_min = rd.number(*n, "exclude.alpha_s_min");
    if (const auto* n = x->get("alpha_s_max")) e.alpha_s_max = rd.number(*n, "exclude.alpha_s_max");
    if (const auto* n = x->get("max_relative_sem")) e.max_relative_sem = rd.number(*n, "exclude.max_relative_sem");
    if (const auto* n = x->get("max_edge_over_stream_width")) {
      e.max_edge_over_stream_width = rd.number(*n, "exclude.max_edge_over_stream_width");
      if (!(*e.max_edge_over_stream_width > 0.0)) rd.fail("exclude.max_edge_over_stream_width", "must be > 0");
    }
    if (const auto* n = x->get("min_steady_windows")) e.min_steady_windows = rd.count(*n, "exclude.min_steady_windows");
    if (const auto* n = x->get("sem_floor_relative")) {
      e.sem_floor_relative = rd.number(*n, "exclude.sem_floor_relative");
      if (!(*e.sem_floor_relative >= 0.0)) rd.fail("exclude.sem_floor_relative", "must be >= 0");
    }
    if (const auto* n = x->get("skip_invalid_points")) e.skip_invalid_points = rd.boolean(*n, "exclude.skip_invalid_points");
    if (const auto* n = x->get("require_same_materials")) {
      e.require_same_materials = rd.boolean(*n, "exclude.require_same_materials");
    }
  }
  if (const auto* p = root["provenance"].as_table()) {
    rd.check_keys(*p, "provenance", {"campaign", "note"});
    if (const auto* n = p->get("campaign")) spec.campaign = rd.text(*n, "provenance.campaign");
    if (const auto* n = p->get("note")) spec.note = rd.text(*n, "provenance.note");
  }
}

void load_fit_spec(const std::filesystem::path& path, FitSpec& spec) {
  std::ifstream in(path);
  if (!in) throw SpecError(path.string() + ": cannot open the fit spec");
  std::ostringstream buf;
  buf << in.rdbuf();
  parse_fit_spec(buf.str(), path.string(), spec);
}

}  // namespace ssdrag::calibrate

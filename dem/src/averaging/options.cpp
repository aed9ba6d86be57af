/// \file options.cpp
/// \brief Averaging options: validation, case-file keys, the mixture of a case.
#include "dem/averaging/options.hpp"

#include <cmath>
#include <limits>
#include <sstream>

#include <toml++/toml.h>

#include "dem/case/case_error.hpp"
#include "dem/case/case_spec.hpp"
#include "ssdrag/error.hpp"

namespace ssdrag::dem::averaging {
namespace {

std::string num(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

[[noreturn]] void bad(const std::string& what) { throw ssdrag::InvalidArgument("averaging: " + what); }

}  // namespace

ForceNormalization parse_normalization(const std::string& name) {
  if (name == "volume") return ForceNormalization::volume;
  if (name == "contacts") return ForceNormalization::contacts;
  bad("normalization = \"" + name + "\" is unknown; valid names are: volume, contacts");
}

const char* to_string(ForceNormalization n) { return n == ForceNormalization::volume ? "volume" : "contacts"; }

void validate(const Options& o) {
  if (!(o.window_s > 0.0) || !std::isfinite(o.window_s)) bad("window = " + num(o.window_s) + " s must be > 0");
  if (o.edges.empty()) bad("edges: give at least one CV edge");
  for (std::size_t i = 0; i < o.edges.size(); ++i) {
    if (!(o.edges[i] > 0.0) || !std::isfinite(o.edges[i])) {
      bad("edges[" + std::to_string(i) + "] = " + num(o.edges[i]) + " must be > 0 (units of d_s + d_b)");
    }
    if (i > 0 && !(o.edges[i] > o.edges[i - 1])) bad("edges must be strictly increasing");
  }
  if (o.sample_every < 1) bad("sample_every = 0 must be >= 1");
  if (!(o.steady_tolerance > 0.0) || !std::isfinite(o.steady_tolerance)) {
    bad("steady_tolerance = " + num(o.steady_tolerance) + " must be > 0");
  }
  if (o.block_min < 2) bad("block_min = " + std::to_string(o.block_min) + " must be >= 2");
}

std::vector<double> Config::edges_m() const {
  std::vector<double> e;
  e.reserve(options.edges.size());
  const double unit = mixture.d_s_m + mixture.d_b_m;
  for (const double x : options.edges) e.push_back(x * unit);
  return e;
}

std::uint64_t Config::window_steps() const {
  if (!(time_step_s > 0.0)) return 1;
  const double n = std::round(options.window_s / time_step_s);
  return n < 1.0 ? 1 : static_cast<std::uint64_t>(n);
}

std::string window_longer_than_run(const Config& c, const std::string& value, const std::string& run,
                                   const std::string& change) {
  const std::string run_s = num(c.run_s());
  return value + " = " + num(c.options.window_s) + " s (" + std::to_string(c.window_steps()) +
         " steps) is longer than the run" + run + " (" + std::to_string(c.total_steps) + " steps = " + run_s +
         " s): no window would be complete; choose " + change + " in (0, " + run_s + "] s";
}

void validate(const Config& c) {
  validate(c.options);
  ssdrag::validate(c.mixture);
  if (!(c.time_step_s > 0.0)) bad("time step = " + num(c.time_step_s) + " s must be > 0");
  const double smallest = c.edges_m().front();
  if (smallest < c.mixture.d_b_m) {
    bad("the smallest CV edge " + num(smallest) + " m is smaller than the big particle (d_b = " +
        num(c.mixture.d_b_m) + " m); the paper starts at d_s + d_b");
  }
}

Options options_from_case_text(const std::string& text, const std::string& file) {
  Options o;
  toml::table top;
  try {
    top = toml::parse(text, file);
  } catch (const toml::parse_error& e) {
    throw CaseError(file + ": " + std::string(e.description()));
  }
  const toml::table* t = top["averaging"].as_table();
  if (t == nullptr) return o;
  const auto where = [&](const char* key, const toml::node& n) {
    return file + ":" + std::to_string(n.source().begin.line) + ": averaging." + key;
  };
  const auto number = [&](const char* key, double& out, double lo_exclusive) {
    const toml::node* n = t->get(key);
    if (n == nullptr) return;
    const std::optional<double> v = n->value<double>();
    if (!v || !std::isfinite(*v) || !(*v > lo_exclusive)) {
      throw CaseError(where(key, *n) + ": must be a number > " + num(lo_exclusive));
    }
    out = *v;
  };
  const auto integer = [&](const char* key, std::uint64_t& out, std::int64_t lo) {
    const toml::node* n = t->get(key);
    if (n == nullptr) return;
    const std::optional<std::int64_t> v = n->is_integer() ? n->value<std::int64_t>() : std::nullopt;
    if (!v || *v < lo) throw CaseError(where(key, *n) + ": must be an integer >= " + std::to_string(lo));
    out = static_cast<std::uint64_t>(*v);
  };
  number("window", o.window_s, 0.0);
  if (const toml::node* n = t->get("edges")) {
    const toml::array* a = n->as_array();
    if (a == nullptr || a->empty()) throw CaseError(where("edges", *n) + ": must be a non-empty array of numbers");
    o.edges.clear();
    for (const toml::node& e : *a) {
      const std::optional<double> v = e.value<double>();
      if (!v || !(*v > 0.0)) throw CaseError(where("edges", *n) + ": every edge must be a number > 0 (d_s + d_b)");
      if (!o.edges.empty() && !(*v > o.edges.back())) throw CaseError(where("edges", *n) + ": must be strictly increasing");
      o.edges.push_back(*v);
    }
  }
  integer("sample_every", o.sample_every, 1);
  if (const toml::node* n = t->get("normalization")) {
    const std::optional<std::string> v = n->value<std::string>();
    if (!v || (*v != "volume" && *v != "contacts")) {
      throw CaseError(where("normalization", *n) + ": must be \"volume\" (the default) or \"contacts\"");
    }
    o.normalization = parse_normalization(*v);
  }
  number("steady_tolerance", o.steady_tolerance, 0.0);
  integer("steady_trim", o.steady_trim, 0);
  integer("block_min", o.block_min, 2);
  return o;
}

std::optional<Config> config_from_case(const CaseSpec& c, bool even_without_section) {
  if (!c.big) return std::nullopt;
  if (!c.averaging && !even_without_section) return std::nullopt;
  std::string small_material;
  double d_s = 0.0;
  if (c.stream) {
    small_material = c.stream->material;
    d_s = c.stream->diameter_m;
  } else {
    for (const ParticleSpec& p : c.particles) {
      if (!p.fixed) {
        small_material = p.material;
        d_s = p.diameter_m;
        break;
      }
    }
  }
  if (small_material.empty()) return std::nullopt;
  const std::size_t is = c.material_index(small_material), ib = c.material_index(c.big->material);
  if (is >= c.materials.size() || ib >= c.materials.size()) return std::nullopt;

  Config cfg;
  cfg.options = options_from_case_text(c.text, c.file);
  if (c.averaging) {  // the case parser's values win where both exist
    cfg.options.window_s = c.averaging->window_s;
    if (!c.averaging->edges.empty()) cfg.options.edges = c.averaging->edges;
  }
  cfg.mixture.d_s_m = d_s;
  cfg.mixture.d_b_m = c.big->diameter_m;
  cfg.mixture.rho_s_kg_m3 = c.materials[is].density_kg_m3;
  cfg.mixture.rho_b_kg_m3 = c.materials[ib].density_kg_m3;
  cfg.mixture.restitution = c.contact.restitution;
  cfg.mixture.friction = c.contact.friction;
  for (const ContactPairSpec& p : c.contact.pairs) {
    if ((p.material_a == small_material && p.material_b == c.big->material) ||
        (p.material_b == small_material && p.material_a == c.big->material)) {
      cfg.mixture.restitution = p.restitution;
      cfg.mixture.friction = p.friction;
    }
  }
  cfg.centre_m = c.big->position_m;
  cfg.time_step_s = c.time.step_s;
  cfg.total_steps = c.step_count();
  validate(cfg);
  return cfg;
}

}  // namespace ssdrag::dem::averaging

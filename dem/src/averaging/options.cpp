/// \file options.cpp
/// \brief Averaging options: validation, case-file keys, the mixture of a case.
#include "dem/averaging/options.hpp"

#include <cmath>
#include <limits>
#include <sstream>

#include <toml++/toml.h>

#include "dem/case/case_error.hpp"
#include "dem/case/case_spec.hpp"
#include "ssdrag/detail/number_text.hpp"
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

/// A case value as typed: the shortest form of a number that reads back as it (0.7, not 0.69999999999999996),
/// strings quoted, arrays element by element.
std::string typed(const toml::node& n) {
  if (auto f = n.as_floating_point()) return ssdrag::detail::shortest_g(f->get());
  if (auto a = n.as_array()) {
    std::string out = "[";
    for (std::size_t i = 0; i < a->size(); ++i) out += (i ? ", " : "") + typed(*a->get(i));
    return out + "]";
  }
  if (n.is_table()) return "{...}";
  std::ostringstream s;
  n.visit([&s](auto&& v) { s << v; });
  return s.str();
}

/// "FILE:LINE: " of a key of [averaging], or "FILE: " when it is not in the file.
std::string at_line(const std::string& file, int line) {
  return line > 0 ? file + ":" + std::to_string(line) + ": " : file + ": ";
}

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

std::string sample_every_longer_than_window(const Config& c, const std::string& every, const std::string& window,
                                            const std::string& allowed) {
  const std::string n = std::to_string(c.window_steps());
  return every + " = " + std::to_string(c.options.sample_every) + " steps is larger than one window (" + window +
         " = " + num(c.options.window_s) + " s = " + n + " steps): windows would hold no CV sample (omega NaN); " +
         (allowed.empty() ? "allowed range [1, " + n + "] steps" : allowed);
}

std::string smallest_edge_smaller_than_big(const Config& c, const std::string& edges) {
  const double unit = c.mixture.d_s_m + c.mixture.d_b_m, first = c.options.edges.front();
  return edges + ": the smallest edge " + num(first) + " (x (d_s + d_b) = " + num(first * unit) +
         " m) is smaller than the big particle (d_b = " + num(c.mixture.d_b_m) + " m): allowed range for the "
         "smallest edge >= d_b / (d_s + d_b) = " + num(c.mixture.d_b_m / unit) + " (x (d_s + d_b) = " +
         num(c.mixture.d_b_m) + " m = d_b; the smallest CV must contain the big particle; the paper starts at 1)";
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
  // Every refusal names FILE:LINE, the key, the value as typed and the allowed range, as the case parser does.
  const auto where = [&](const char* key, const toml::node& n) {
    return file + ":" + std::to_string(n.source().begin.line) + ": averaging." + key + " = " + typed(n);
  };
  const auto number = [&](const char* key, double& out, double lo_exclusive) {
    const toml::node* n = t->get(key);
    if (n == nullptr) return;
    const std::optional<double> v = n->is_number() ? n->value<double>() : std::nullopt;
    if (!v || !std::isfinite(*v) || !(*v > lo_exclusive)) {
      throw CaseError(where(key, *n) + (v ? " is outside the allowed range (" : ": expected a number in (") +
                      num(lo_exclusive) + ", inf)");
    }
    out = *v;
  };
  const auto integer = [&](const char* key, std::uint64_t& out, std::int64_t lo) {
    const toml::node* n = t->get(key);
    if (n == nullptr) return;
    const std::optional<std::int64_t> v = n->is_integer() ? n->value<std::int64_t>() : std::nullopt;
    if (!v || *v < lo) {
      throw CaseError(where(key, *n) + (v ? " is outside the allowed range (an integer >= " : ": expected an integer >= ") +
                      std::to_string(lo) + (v ? ")" : ""));
    }
    out = static_cast<std::uint64_t>(*v);
  };
  number("window", o.window_s, 0.0);
  if (const toml::node* n = t->get("edges")) {
    const toml::array* a = n->as_array();
    if (a == nullptr || a->empty()) {
      throw CaseError(where("edges", *n) + ": expected a non-empty array of numbers > 0 (units of d_s + d_b)");
    }
    o.edges.clear();
    for (const toml::node& e : *a) {
      const std::optional<double> v = e.is_number() ? e.value<double>() : std::nullopt;
      if (!v || !(*v > 0.0) || !std::isfinite(*v)) {
        throw CaseError(where("edges", *n) + ": the edge " + typed(e) +
                        " is outside the allowed range (0, inf) (units of d_s + d_b)");
      }
      if (!o.edges.empty() && !(*v > o.edges.back())) throw CaseError(where("edges", *n) + ": must be strictly increasing");
      o.edges.push_back(*v);
    }
  }
  integer("sample_every", o.sample_every, 1);
  if (const toml::node* n = t->get("normalization")) {
    const std::optional<std::string> v = n->value<std::string>();
    if (!v || (*v != "volume" && *v != "contacts")) {
      throw CaseError(where("normalization", *n) + ": allowed \"volume\" (the default) or \"contacts\"");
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
  // The smallest CV must contain the big particle: refused with the key's line and the value as typed (in
  // units of d_s + d_b), before validate's generic wording in metres.
  const double unit = cfg.mixture.d_s_m + cfg.mixture.d_b_m;
  if (!cfg.options.edges.empty() && cfg.options.edges.front() * unit < cfg.mixture.d_b_m) {
    std::string list;
    for (const double e : cfg.options.edges) list += (list.empty() ? "" : ", ") + num(e);
    throw CaseError(at_line(c.file, c.averaging ? c.averaging->edges_line : 0) +
                    smallest_edge_smaller_than_big(cfg, "averaging.edges = [" + list + "]"));
  }
  validate(cfg);
  return cfg;
}

}  // namespace ssdrag::dem::averaging

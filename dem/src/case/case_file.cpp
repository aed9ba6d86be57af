/// \file case_file.cpp
/// \brief TOML case-file parsing and checking (toml++ 3). Every section is walked by a `Section` that knows its
/// keys: unknown keys are rejected before any value is read, so a misspelling never falls back to a default.
#include "dem/case/case_file.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include <toml++/toml.h>

#include "dem/case/case_error.hpp"
#include "dem/case/relaxed_stream.hpp"
#include "ssdrag/detail/number_text.hpp"

namespace ssdrag::dem {

std::size_t CaseSpec::material_index(const std::string& name) const {
  for (std::size_t i = 0; i < materials.size(); ++i) {
    if (materials[i].name == name) return i;
  }
  return materials.size();
}

std::uint64_t CaseSpec::step_count() const {
  return static_cast<std::uint64_t>(std::llround(time.end_s / time.step_s));
}

namespace {

constexpr double inf = std::numeric_limits<double>::infinity();

/// An interval of allowed values, printed in the usual notation: (0, inf), [0, 0.5], (0.05, 1].
struct Range {
  double lo = -inf, hi = inf;
  bool lo_open = true, hi_open = true;

  [[nodiscard]] bool contains(double v) const {
    if (!std::isfinite(v)) return false;
    if (lo_open ? !(v > lo) : !(v >= lo)) return false;
    if (hi_open ? !(v < hi) : !(v <= hi)) return false;
    return true;
  }
  [[nodiscard]] std::string text() const {
    std::ostringstream s;
    s << (lo_open ? "(" : "[") << lo << ", " << hi << (hi_open ? ")" : "]");
    return s.str();
  }
};
constexpr Range positive{0.0, inf, true, true};
constexpr Range non_negative{0.0, inf, false, true};
constexpr Range finite{-inf, inf, true, true};

std::string type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::table: return "a table";
    case toml::node_type::array: return "an array";
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a floating-point number";
    case toml::node_type::boolean: return "a boolean";
    case toml::node_type::date: return "a date";
    case toml::node_type::time: return "a time";
    case toml::node_type::date_time: return "a date-time";
    default: return "nothing";
  }
}

/// The shortest form of `v` that reads back as `v`, e.g. 0.7, not 0.69999999999999996.
using ssdrag::detail::shortest_g;

std::string show(const toml::node& n) {
  std::ostringstream s;
  if (n.is_table()) return "{...}";
  if (auto f = n.as_floating_point()) return shortest_g(f->get());
  n.visit([&s](auto&& v) { s << v; });
  std::string out = s.str();
  if (out.size() > 60) out = out.substr(0, 57) + "...";
  return out;
}

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0U : 1U)});
      diag = up;
    }
  }
  return row[b.size()];
}

/// The file name and, once known, a line, as the start of every message.
class Context {
 public:
  explicit Context(std::string file) : file_(std::move(file)) {}
  [[nodiscard]] std::string at(const toml::node* n) const {
    if (n != nullptr && n->source().begin.line > 0) {
      return file_ + ":" + std::to_string(n->source().begin.line) + ": ";
    }
    return file_ + ": ";
  }
  [[noreturn]] void fail(const toml::node* n, const std::string& what) const { throw CaseError(at(n) + what); }
  [[nodiscard]] const std::string& file() const { return file_; }

 private:
  std::string file_;
};

/// One TOML table with a known set of keys. `path` is the dotted prefix used in messages ("stream",
/// "particles[2]", "materials.glass").
class Section {
 public:
  Section(const Context& ctx, const toml::table& t, std::string path, std::vector<std::string_view> known)
      : ctx_(ctx), t_(t), path_(std::move(path)), known_(std::move(known)) {
    for (auto&& [k, v] : t_) {
      const std::string_view key = k.str();
      if (std::find(known_.begin(), known_.end(), key) != known_.end()) continue;
      std::string msg = "unknown key '" + name(key) + "' in " + where_text() + " (";
      std::string_view best;
      std::size_t best_d = 3;
      for (auto kn : known_) {
        const std::size_t d = edit_distance(key, kn);
        if (d < best_d) { best_d = d; best = kn; }
      }
      if (!best.empty()) msg += "did you mean '" + std::string(best) + "'? ";
      msg += "known keys:";
      for (std::size_t i = 0; i < known_.size(); ++i) msg += (i ? ", " : " ") + std::string(known_[i]);
      msg += ")";
      ctx_.fail(&v, msg);
    }
  }

  [[nodiscard]] std::string name(std::string_view key) const {
    return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
  }
  [[nodiscard]] const toml::node* find(std::string_view key) const { return t_.get(key); }
  [[nodiscard]] const toml::node& require(std::string_view key) const {
    const toml::node* n = t_.get(key);
    if (n == nullptr) ctx_.fail(&t_, "missing key '" + name(key) + "' in " + where_text());
    return *n;
  }

  [[nodiscard]] double number_of(const toml::node& n, const std::string& key_name, const Range& r,
                                 std::string_view unit) const {
    double v = 0.0;
    if (auto i = n.as_integer()) {
      v = static_cast<double>(i->get());
    } else if (auto f = n.as_floating_point()) {
      v = f->get();
    } else {
      ctx_.fail(&n, key_name + ": expected a number" + unit_text(unit) + ", got " + type_name(n) + " (" + show(n) + ")");
    }
    if (!r.contains(v)) {
      ctx_.fail(&n, key_name + " = " + show(n) + unit_text(unit) + " is outside the allowed range " + r.text());
    }
    return v;
  }
  [[nodiscard]] double number(std::string_view key, const Range& r, std::string_view unit) const {
    return number_of(require(key), name(key), r, unit);
  }
  [[nodiscard]] std::optional<double> opt_number(std::string_view key, const Range& r, std::string_view unit) const {
    const toml::node* n = find(key);
    if (n == nullptr) return std::nullopt;
    return number_of(*n, name(key), r, unit);
  }
  [[nodiscard]] double number_or(std::string_view key, double def, const Range& r, std::string_view unit) const {
    return opt_number(key, r, unit).value_or(def);
  }

  [[nodiscard]] std::uint64_t integer_or(std::string_view key, std::uint64_t def, std::int64_t lo,
                                         std::int64_t hi) const {
    const toml::node* n = find(key);
    if (n == nullptr) return def;
    auto i = n->as_integer();
    if (!i) ctx_.fail(n, name(key) + ": expected an integer, got " + type_name(*n) + " (" + show(*n) + ")");
    const std::int64_t v = i->get();
    if (v < lo || v > hi) {
      // No upper bound (the largest integer) is not worth printing: "an integer >= 1", not "[1, 9223372036854775807]".
      const std::string allowed = hi == std::numeric_limits<std::int64_t>::max()
                                      ? "(an integer >= " + std::to_string(lo) + ")"
                                      : "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
      ctx_.fail(n, name(key) + " = " + std::to_string(v) + " is outside the allowed range " + allowed);
    }
    return static_cast<std::uint64_t>(v);
  }

  [[nodiscard]] std::string string(std::string_view key) const {
    const toml::node& n = require(key);
    auto s = n.as_string();
    if (!s) ctx_.fail(&n, name(key) + ": expected a string, got " + type_name(n) + " (" + show(n) + ")");
    return s->get();
  }

  [[nodiscard]] bool boolean_or(std::string_view key, bool def) const {
    const toml::node* n = find(key);
    if (n == nullptr) return def;
    auto b = n->as_boolean();
    if (!b) ctx_.fail(n, name(key) + ": expected true or false, got " + type_name(*n) + " (" + show(*n) + ")");
    return b->get();
  }

  [[nodiscard]] Vec3 vec3_of(const toml::node& n, const std::string& key_name, std::string_view unit) const {
    auto a = n.as_array();
    if (!a || a->size() != 3) {
      ctx_.fail(&n, key_name + ": expected an array of 3 numbers" + unit_text(unit) + ", got " +
                        (a ? "an array of " + std::to_string(a->size()) : type_name(n)) + " (" + show(n) + ")");
    }
    double c[3];
    for (std::size_t i = 0; i < 3; ++i) c[i] = number_of(*a->get(i), key_name + "[" + std::to_string(i) + "]", finite, unit);
    return {c[0], c[1], c[2]};
  }
  [[nodiscard]] Vec3 vec3(std::string_view key, std::string_view unit) const {
    return vec3_of(require(key), name(key), unit);
  }
  [[nodiscard]] std::optional<Vec3> opt_vec3(std::string_view key, std::string_view unit) const {
    const toml::node* n = find(key);
    if (n == nullptr) return std::nullopt;
    return vec3_of(*n, name(key), unit);
  }

  [[nodiscard]] std::vector<double> numbers(std::string_view key, const Range& r, std::string_view unit) const {
    const toml::node& n = require(key);
    return numbers_of(n, name(key), r, unit);
  }
  [[nodiscard]] std::vector<double> numbers_of(const toml::node& n, const std::string& key_name, const Range& r,
                                               std::string_view unit) const {
    auto a = n.as_array();
    if (!a) ctx_.fail(&n, key_name + ": expected an array of numbers" + unit_text(unit) + ", got " + type_name(n) + " (" + show(n) + ")");
    std::vector<double> out;
    for (std::size_t i = 0; i < a->size(); ++i) {
      out.push_back(number_of(*a->get(i), key_name + "[" + std::to_string(i) + "]", r, unit));
    }
    return out;
  }

  /// A sub-table that must be a table if present.
  [[nodiscard]] const toml::table* table(std::string_view key) const {
    const toml::node* n = find(key);
    if (n == nullptr) return nullptr;
    auto t = n->as_table();
    if (!t) ctx_.fail(n, name(key) + ": expected a table [" + name(key) + "], got " + type_name(*n) + " (" + show(*n) + ")");
    return t;
  }

  [[noreturn]] void fail(const toml::node* n, const std::string& what) const { ctx_.fail(n, what); }
  [[nodiscard]] const Context& context() const { return ctx_; }
  [[nodiscard]] const toml::table& node() const { return t_; }

 private:
  static std::string unit_text(std::string_view unit) {
    return unit.empty() ? std::string() : " [" + std::string(unit) + "]";
  }
  [[nodiscard]] std::string where_text() const { return path_.empty() ? "the top level" : "[" + path_ + "]"; }

  const Context& ctx_;
  const toml::table& t_;
  std::string path_;
  std::vector<std::string_view> known_;
};

std::string material_ref(const Section& s, std::string_view key, const std::vector<MaterialSpec>& materials) {
  const std::string m = s.string(key);
  for (const auto& mat : materials) {
    if (mat.name == m) return m;
  }
  std::string names;
  for (std::size_t i = 0; i < materials.size(); ++i) names += (i ? ", " : "") + materials[i].name;
  s.fail(s.find(key), s.name(key) + " = \"" + m + "\" is not a material of [materials] (defined: " + names + ")");
}

const Range poisson_range{0.0, 0.5, false, false};
const Range restitution_range{0.05, 1.0, true, false};
const Range stream_fraction_range{0.0, max_stream_solid_fraction, true, false};
const Range relaxed_fraction_range{0.0, max_relaxed_solid_fraction, true, false};
const Range dt_fraction_range{0.0, 1.0, true, false};

void parse_materials(const Section& top, CaseSpec& c) {
  const toml::table* mats = top.table("materials");
  if (mats == nullptr) {
    top.fail(nullptr, "missing section [materials] (at least one [materials.NAME] with density, youngs_modulus, "
                      "poisson_ratio)");
  }
  for (auto&& [k, v] : *mats) {
    const std::string name(k.str());
    auto t = v.as_table();
    if (!t) top.fail(&v, "materials." + name + ": expected a table [materials." + name + "], got " + type_name(v));
    Section s(top.context(), *t, "materials." + name, {"density", "youngs_modulus", "poisson_ratio"});
    MaterialSpec m;
    m.name = name;
    m.density_kg_m3 = s.number("density", positive, "kg/m^3");
    m.youngs_modulus_Pa = s.number("youngs_modulus", positive, "Pa");
    m.poisson_ratio = s.number("poisson_ratio", poisson_range, "");
    c.materials.push_back(m);
  }
  if (c.materials.empty()) top.fail(mats, "[materials] defines no material (write [materials.NAME])");
}

void parse_contact(const Section& top, CaseSpec& c) {
  const toml::table* t = top.table("contact");
  if (t == nullptr) top.fail(nullptr, "missing section [contact] (keys restitution, friction)");
  Section s(top.context(), *t, "contact", {"restitution", "friction", "pairs"});
  c.contact.restitution = s.number("restitution", restitution_range, "");
  c.contact.friction = s.number("friction", non_negative, "");
  if (const toml::node* p = s.find("pairs")) {
    auto arr = p->as_array();
    if (!arr || !arr->is_array_of_tables()) {
      s.fail(p, "contact.pairs: expected an array of tables, written [[contact.pairs]], got " + type_name(*p));
    }
    for (std::size_t i = 0; i < arr->size(); ++i) {
      const std::string path = "contact.pairs[" + std::to_string(i) + "]";
      Section ps(top.context(), *arr->get(i)->as_table(), path, {"materials", "restitution", "friction"});
      const toml::node& mn = ps.require("materials");
      auto ma = mn.as_array();
      if (!ma || ma->size() != 2 || !ma->get(0)->is_string() || !ma->get(1)->is_string()) {
        ps.fail(&mn, path + ".materials: expected two material names, e.g. [\"glass\", \"steel\"], got " + show(mn));
      }
      ContactPairSpec pair;
      pair.material_a = ma->get(0)->as_string()->get();
      pair.material_b = ma->get(1)->as_string()->get();
      for (const auto* m : {&pair.material_a, &pair.material_b}) {
        if (c.material_index(*m) == c.materials.size()) {
          ps.fail(&mn, path + ".materials: \"" + *m + "\" is not a material of [materials]");
        }
      }
      pair.restitution = ps.number_or("restitution", c.contact.restitution, restitution_range, "");
      pair.friction = ps.number_or("friction", c.contact.friction, non_negative, "");
      for (const auto& q : c.contact.pairs) {
        if ((q.material_a == pair.material_a && q.material_b == pair.material_b) ||
            (q.material_a == pair.material_b && q.material_b == pair.material_a)) {
          ps.fail(&mn, path + ".materials: the pair (" + pair.material_a + ", " + pair.material_b +
                           ") is given twice in [[contact.pairs]]");
        }
      }
      c.contact.pairs.push_back(pair);
    }
  }
}

void parse_big(const Section& top, CaseSpec& c) {
  const toml::table* t = top.table("big");
  if (t == nullptr) return;
  Section s(top.context(), *t, "big", {"material", "diameter", "position"});
  BigSpec b;
  b.material = material_ref(s, "material", c.materials);
  b.diameter_m = s.number("diameter", positive, "m");
  b.position_m = s.opt_vec3("position", "m").value_or(Vec3{});
  c.big = b;
}

void parse_stream(const Section& top, CaseSpec& c) {
  const toml::table* t = top.table("stream");
  if (t == nullptr) return;
  Section s(top.context(), *t, "stream",
            {"material", "diameter", "width", "height", "solid_fraction", "velocity", "gap", "seed", "max_attempts",
             "placement", "sweeps"});
  if (!c.big) s.fail(t, "[stream] needs a [big] section: the stream is centred laterally on the big particle");
  StreamSpec st;
  st.material = material_ref(s, "material", c.materials);
  st.diameter_m = s.number("diameter", positive, "m");
  st.width_m = s.number("width", positive, "m");
  st.height_m = s.number("height", positive, "m");
  const auto num = [](double v) {
    std::ostringstream o;
    o << v;
    return o.str();
  };
  if (const toml::node* pn = s.find("placement")) {
    const auto v = pn->as_string();
    const std::string how = v ? v->get() : std::string();
    if (how == "sequential") {
      st.placement = StreamSpec::Placement::sequential;
    } else if (how == "relaxed") {
      st.placement = StreamSpec::Placement::relaxed;
    } else {
      s.fail(pn, "stream.placement = " + show(*pn) + ": allowed \"sequential\" (random sequential addition, the "
                 "default, solid fractions up to " + num(max_stream_solid_fraction) + ") or \"relaxed\" (dense "
                 "streams up to " + num(max_relaxed_solid_fraction) + ", dem/README.md)");
    }
  }
  const bool relaxed = st.placement == StreamSpec::Placement::relaxed;
  const toml::node& fn = s.require("solid_fraction");
  const double phi = s.number_of(fn, "stream.solid_fraction", finite, "");
  const Range& fraction_range = relaxed ? relaxed_fraction_range : stream_fraction_range;
  if (!(phi > 0.0)) {  // a range error, not a placement limit: only the upper end is one
    s.fail(&fn, "stream.solid_fraction = " + show(fn) + " is outside the allowed range " + fraction_range.text() +
                    " (it must be > 0)");
  }
  if (!fraction_range.contains(phi)) {
    s.fail(&fn, "stream.solid_fraction = " + show(fn) + " cannot be reached by the " +
                (relaxed ? std::string("relaxed placement: allowed range ") + fraction_range.text() +
                               " (above it the relaxed spheres lock into a near-rigid network)"
                         : std::string("random non-overlapping placement: allowed range ") + fraction_range.text() +
                               " (random sequential addition jams near 0.38, lower near the stream's faces; "
                               "stream.placement = \"relaxed\" reaches " + num(max_relaxed_solid_fraction) + ")"));
  }
  st.solid_fraction = phi;
  if (const toml::node* wn = s.find("sweeps"); wn != nullptr && !relaxed) {
    s.fail(wn, "stream.sweeps: the Monte Carlo sweeps of stream.placement = \"relaxed\"; this stream is placed "
               "by random sequential addition (no stream.placement, or \"sequential\")");
  }
  st.sweeps = s.integer_or("sweeps", default_relaxed_sweeps, 0, 1000000);
  const toml::node& vn = s.require("velocity");
  st.velocity_m_s = s.vec3_of(vn, "stream.velocity", "m/s");
  if (st.velocity_m_s.z == 0.0) {
    s.fail(&vn, "stream.velocity = " + show(vn) + ": the z component must be non-zero (the stream moves along z "
                "towards the big particle: it is placed above it for velocity.z < 0, below for > 0)");
  }
  st.gap_m = s.number("gap", non_negative, "m");
  st.seed = s.integer_or("seed", 1, 0, std::numeric_limits<std::int64_t>::max());
  st.max_attempts = s.integer_or("max_attempts", st.max_attempts, 1, 1000000000);
  const double min_edge = std::min(st.width_m, st.height_m);
  if (min_edge <= st.diameter_m) {
    s.fail(t, "stream.width = " + std::to_string(st.width_m) + " m and stream.height = " + std::to_string(st.height_m) +
                  " m must both exceed stream.diameter = " + std::to_string(st.diameter_m) + " m");
  }
  c.stream = st;
}

void parse_particles(const Section& top, CaseSpec& c) {
  const toml::node* p = top.find("particles");
  if (p == nullptr) return;
  auto arr = p->as_array();
  if (!arr || !arr->is_array_of_tables()) {
    top.fail(p, "particles: expected an array of tables, written [[particles]], got " + type_name(*p));
  }
  for (std::size_t i = 0; i < arr->size(); ++i) {
    const std::string path = "particles[" + std::to_string(i) + "]";
    Section s(top.context(), *arr->get(i)->as_table(), path,
              {"material", "diameter", "position", "velocity", "angular_velocity", "fixed"});
    ParticleSpec q;
    q.material = material_ref(s, "material", c.materials);
    q.diameter_m = s.number("diameter", positive, "m");
    q.position_m = s.vec3("position", "m");
    q.velocity_m_s = s.opt_vec3("velocity", "m/s").value_or(Vec3{});
    q.angular_velocity_rad_s = s.opt_vec3("angular_velocity", "rad/s").value_or(Vec3{});
    q.fixed = s.boolean_or("fixed", false);
    if (q.fixed && (!(q.velocity_m_s == Vec3{}) || !(q.angular_velocity_rad_s == Vec3{}))) {
      s.fail(s.find("velocity") ? s.find("velocity") : s.find("angular_velocity"),
             path + ": a fixed particle does not move: its velocity and angular_velocity must be zero");
    }
    c.particles.push_back(q);
  }
}

void parse_time(const Section& top, CaseSpec& c) {
  const toml::table* t = top.table("time");
  if (t == nullptr) top.fail(nullptr, "missing section [time] (keys step, end)");
  Section s(top.context(), *t, "time", {"step", "end", "max_impact_speed", "dt_fraction"});
  c.time.step_s = s.number("step", positive, "s");
  c.time.step_line = static_cast<int>(s.require("step").source().begin.line);
  c.time.end_s = s.number("end", positive, "s");
  c.time.max_impact_speed_m_s = s.opt_number("max_impact_speed", positive, "m/s");
  c.time.dt_fraction = s.number_or("dt_fraction", c.time.dt_fraction, dt_fraction_range, "");
  if (c.time.end_s < c.time.step_s) {
    s.fail(s.find("end"), "time.end = " + show(*s.find("end")) + " s is shorter than one time step (time.step = " +
                              show(*s.find("step")) + " s)");
  }
  if (c.time.end_s / c.time.step_s > 1.0e12) {
    s.fail(s.find("end"), "time.end / time.step exceeds 1e12 steps");
  }
}

void parse_averaging(const Section& top, CaseSpec& c) {
  const toml::table* t = top.table("averaging");
  if (t == nullptr) return;
  // window and edges are checked here; the other keys belong to the averaging (dem/averaging/options.hpp),
  // which reads and checks them itself from the case text.
  Section s(top.context(), *t, "averaging",
            {"window", "edges", "sample_every", "normalization", "steady_tolerance", "steady_trim", "block_min"});
  AveragingSpec a;
  a.window_s = s.number_or("window", a.window_s, positive, "s");
  const auto line_of = [&s](std::string_view key) {
    const toml::node* n = s.find(key);
    return n != nullptr ? static_cast<int>(n->source().begin.line) : 0;
  };
  a.window_line = line_of("window");
  a.edges_line = line_of("edges");
  a.sample_every_line = line_of("sample_every");
  // Windows are whole time steps (N_t = round(window / step)): one shorter than a step would be rounded up to
  // one-step windows, each with at most one CV sample (time is parsed before [averaging]).
  if (const toml::node* w = s.find("window"); w != nullptr && a.window_s < c.time.step_s * (1.0 - 1e-9)) {
    s.fail(w, "averaging.window = " + show(*w) + " s is shorter than one time step (time.step = " +
                  shortest_g(c.time.step_s) + " s): allowed range >= " + shortest_g(c.time.step_s) +
                  " s (windows are whole time steps: round(window / time.step))");
  }
  if (const toml::node* e = s.find("edges")) {
    a.edges = s.numbers_of(*e, "averaging.edges", positive, "d_s + d_b");
    if (a.edges.empty()) s.fail(e, "averaging.edges: give at least one CV edge");
    for (std::size_t i = 1; i < a.edges.size(); ++i) {
      if (!(a.edges[i] > a.edges[i - 1])) s.fail(e, "averaging.edges = " + show(*e) + ": must be strictly increasing");
    }
  } else {
    a.edges = {1.0};
  }
  c.averaging = a;
}

void parse_output(const Section& top, CaseSpec& c) {
  const toml::table* t = top.table("output");
  if (t == nullptr) return;
  Section s(top.context(), *t, "output", {"force_every", "snapshot_times", "checkpoint_every"});
  constexpr std::int64_t big_int = std::numeric_limits<std::int64_t>::max();
  c.output.force_every = s.integer_or("force_every", 1, 1, big_int);
  c.output.checkpoint_every = s.integer_or("checkpoint_every", c.output.checkpoint_every, 1, big_int);
  if (const toml::node* n = s.find("snapshot_times")) {
    const Range r{0.0, c.time.end_s * (1.0 + 1e-12), false, false};
    c.output.snapshot_times_s = s.numbers_of(*n, "output.snapshot_times", r, "s");
    for (std::size_t i = 1; i < c.output.snapshot_times_s.size(); ++i) {
      const auto step_of = [&c](double tt) { return std::llround(tt / c.time.step_s); };
      if (step_of(c.output.snapshot_times_s[i]) <= step_of(c.output.snapshot_times_s[i - 1])) {
        s.fail(n, "output.snapshot_times = " + show(*n) +
                      ": must be strictly increasing, at least one time step (time.step) apart");
      }
    }
  }
}

void parse_domain(const Section& top, CaseSpec& c) {
  const toml::table* t = top.table("domain");
  if (t == nullptr) return;
  Section s(top.context(), *t, "domain", {"lo", "hi", "margin", "downstream"});
  c.domain.lo_m = s.opt_vec3("lo", "m");
  c.domain.hi_m = s.opt_vec3("hi", "m");
  c.domain.margin_m = s.opt_number("margin", non_negative, "m");
  c.domain.downstream_m = s.opt_number("downstream", positive, "m");
  if (c.domain.lo_m.has_value() != c.domain.hi_m.has_value()) {
    s.fail(t, "[domain]: give both lo and hi, or neither");
  }
  if (c.domain.lo_m && (c.domain.margin_m || c.domain.downstream_m)) {
    s.fail(t, "[domain]: lo/hi (an explicit box) and margin/downstream (an automatic box) exclude each other");
  }
  if (c.domain.lo_m) {
    const Vec3 lo = *c.domain.lo_m, hi = *c.domain.hi_m;
    if (!(lo.x < hi.x && lo.y < hi.y && lo.z < hi.z)) s.fail(t, "[domain]: lo must be below hi in x, y and z");
  }
}

void parse_physics(const Section& top, CaseSpec& c) {
  const toml::table* t = top.table("physics");
  if (t == nullptr) return;
  Section s(top.context(), *t, "physics", {"body_acceleration"});
  c.body_acceleration_m_s2 = s.opt_vec3("body_acceleration", "m/s^2").value_or(Vec3{});
}

}  // namespace

CaseSpec parse_case(std::string_view text, const std::string& file) {
  toml::table root;
  try {
    root = toml::parse(text, file);
  } catch (const toml::parse_error& e) {
    throw CaseError(file + ":" + std::to_string(e.source().begin.line) + ": not valid TOML: " +
                    std::string(e.description()));
  }
  const Context ctx(file);
  const Section top(ctx, root, "",
                    {"materials", "contact", "big", "stream", "particles", "time", "averaging", "output", "domain",
                     "physics"});
  CaseSpec c;
  c.file = file;
  c.text = std::string(text);
  parse_materials(top, c);
  parse_contact(top, c);
  parse_big(top, c);
  parse_stream(top, c);
  parse_particles(top, c);
  parse_time(top, c);
  parse_averaging(top, c);
  parse_output(top, c);
  parse_domain(top, c);
  parse_physics(top, c);
  if (!c.big && !c.stream && c.particles.empty()) {
    throw CaseError(file + ": the case has no particles: give [big] and [stream], or [[particles]]");
  }
  return c;
}

CaseSpec load_case(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw CaseError(path + ": cannot open the case file");
  std::ostringstream s;
  s << in.rdbuf();
  if (in.bad()) throw CaseError(path + ": cannot read the case file");
  return parse_case(s.str(), path);
}

}  // namespace ssdrag::dem

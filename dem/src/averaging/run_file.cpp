/// \file run_file.cpp
/// \brief /averaging, /summary and /cv_samples in the run file (HDF5 C API), and the recomputation.
#include "dem/averaging/run_file.hpp"

#include <hdf5.h>

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <optional>
#include <sstream>

#include "dem/averaging/control_volumes.hpp"
#include "dem/case/case_error.hpp"
#include "dem/case/case_file.hpp"
#include "dem/case/case_spec.hpp"
#include "../io/h5.hpp"
#include "ssdrag/detail/atomic_file.hpp"
#include "ssdrag/detail/number_text.hpp"
#include "ssdrag/error.hpp"

namespace ssdrag::dem::averaging {
namespace {

// The DEM's one HDF5 wrapper (dem/src/io/h5.hpp): owned identifiers and checked calls.
using Id = io::h5::Handle;
using io::h5::check;

bool exists(hid_t loc, const std::string& path) {
  std::size_t pos = path.front() == '/' ? 1 : 0;
  while (true) {
    const std::size_t next = path.find('/', pos);
    if (H5Lexists(loc, path.substr(0, next).c_str(), H5P_DEFAULT) <= 0) return false;
    if (next == std::string::npos) return true;
    pos = next + 1;
  }
}

void attr(hid_t loc, const std::string& name, hid_t type, const void* value) {
  if (H5Aexists(loc, name.c_str()) > 0) check(H5Adelete(loc, name.c_str()), "delete attribute " + name);
  Id space = check(H5Screate(H5S_SCALAR), "create dataspace");
  Id a = check(H5Acreate2(loc, name.c_str(), type, space.get(), H5P_DEFAULT, H5P_DEFAULT), "create attribute " + name);
  check(H5Awrite(a.get(), type, value), "write attribute " + name);
}
void attr(hid_t loc, const std::string& name, double v) { attr(loc, name, H5T_NATIVE_DOUBLE, &v); }
void attr_u64(hid_t loc, const std::string& name, std::uint64_t v) { attr(loc, name, H5T_NATIVE_UINT64, &v); }
void attr(hid_t loc, const std::string& name, const std::string& v) {
  Id type = check(H5Tcopy(H5T_C_S1), "copy string type");
  check(H5Tset_size(type.get(), H5T_VARIABLE), "set string size");
  check(H5Tset_cset(type.get(), H5T_CSET_UTF8), "set character set");
  const char* p = v.c_str();
  attr(loc, name, type.get(), &p);
}

template <class T>
hid_t native();
template <>
hid_t native<double>() { return H5T_NATIVE_DOUBLE; }
template <>
hid_t native<std::uint64_t>() { return H5T_NATIVE_UINT64; }
template <>
hid_t native<std::uint8_t>() { return H5T_NATIVE_UINT8; }

template <class T>
void dataset(hid_t loc, const std::string& name, const std::vector<T>& v, std::vector<hsize_t> dims,
             const std::string& units, const std::string& description) {
  hsize_t n = 1;
  for (const hsize_t d : dims) n *= d;
  if (n != v.size()) throw RunFileError("internal: dataset " + name + " has the wrong size");
  Id space = check(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), "create dataspace " + name);
  Id ds = check(H5Dcreate2(loc, name.c_str(), native<T>(), space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                "create dataset " + name);
  if (n > 0) check(H5Dwrite(ds.get(), native<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), "write " + name);
  attr(ds.get(), "units", units);
  if (!description.empty()) attr(ds.get(), "description", description);
}

struct Array {
  std::vector<double> v;
  std::vector<hsize_t> dims;
};

Array read(hid_t loc, const std::string& name) {
  Id ds = check(H5Dopen2(loc, name.c_str(), H5P_DEFAULT), "open dataset " + name);
  Id space = check(H5Dget_space(ds.get()), "get dataspace of " + name);
  const int rank = H5Sget_simple_extent_ndims(space.get());
  if (rank < 0) throw RunFileError("HDF5: cannot read the shape of " + name);
  Array a;
  a.dims.assign(static_cast<std::size_t>(rank), 0);
  if (rank > 0) H5Sget_simple_extent_dims(space.get(), a.dims.data(), nullptr);
  hsize_t n = 1;
  for (const hsize_t d : a.dims) n *= d;
  a.v.assign(static_cast<std::size_t>(n), 0.0);
  if (n > 0) check(H5Dread(ds.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, a.v.data()), "read " + name);
  return a;
}

std::vector<std::uint64_t> read_u64(hid_t loc, const std::string& name) {
  Id ds = check(H5Dopen2(loc, name.c_str(), H5P_DEFAULT), "open dataset " + name);
  Id space = check(H5Dget_space(ds.get()), "get dataspace of " + name);
  const hssize_t n = H5Sget_simple_extent_npoints(space.get());
  std::vector<std::uint64_t> v(static_cast<std::size_t>(std::max<hssize_t>(n, 0)));
  if (!v.empty()) check(H5Dread(ds.get(), H5T_NATIVE_UINT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), "read " + name);
  return v;
}

std::vector<std::uint8_t> read_u8(hid_t loc, const std::string& name) {
  Id ds = check(H5Dopen2(loc, name.c_str(), H5P_DEFAULT), "open dataset " + name);
  Id space = check(H5Dget_space(ds.get()), "get dataspace of " + name);
  const hssize_t n = H5Sget_simple_extent_npoints(space.get());
  std::vector<std::uint8_t> v(static_cast<std::size_t>(std::max<hssize_t>(n, 0)));
  if (!v.empty()) check(H5Dread(ds.get(), H5T_NATIVE_UINT8, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), "read " + name);
  return v;
}

double read_double_attr(hid_t loc, const std::string& name) {
  Id a = check(H5Aopen(loc, name.c_str(), H5P_DEFAULT), "open attribute " + name);
  double v = 0.0;
  check(H5Aread(a.get(), H5T_NATIVE_DOUBLE, &v), "read attribute " + name);
  return v;
}

std::uint64_t read_u64_attr(hid_t loc, const std::string& name) {
  Id a = check(H5Aopen(loc, name.c_str(), H5P_DEFAULT), "open attribute " + name);
  std::uint64_t v = 0;
  check(H5Aread(a.get(), H5T_NATIVE_UINT64, &v), "read attribute " + name);
  return v;
}

std::string read_string_attr(hid_t loc, const std::string& name) {
  Id a = check(H5Aopen(loc, name.c_str(), H5P_DEFAULT), "open attribute " + name);
  Id ftype = check(H5Aget_type(a.get()), "get type of attribute " + name);
  if (H5Tget_class(ftype.get()) != H5T_STRING) throw RunFileError("attribute " + name + " is not a string");
  if (H5Tis_variable_str(ftype.get()) > 0) {
    Id mtype = check(H5Tcopy(H5T_C_S1), "copy string type");
    H5Tset_size(mtype.get(), H5T_VARIABLE);
    H5Tset_cset(mtype.get(), H5Tget_cset(ftype.get()));
    char* p = nullptr;
    check(H5Aread(a.get(), mtype.get(), &p), "read attribute " + name);
    std::string s = p != nullptr ? p : "";
    H5free_memory(p);
    return s;
  }
  const std::size_t n = H5Tget_size(ftype.get());
  std::string s(n, '\0');
  Id mtype = check(H5Tcopy(H5T_C_S1), "copy string type");
  H5Tset_size(mtype.get(), n);
  check(H5Aread(a.get(), mtype.get(), s.data()), "read attribute " + name);
  s.resize(std::strlen(s.c_str()));
  return s;
}

Id open_file(const std::string& path, bool writable) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  return check(H5Fopen(path.c_str(), writable ? H5F_ACC_RDWR : H5F_ACC_RDONLY, H5P_DEFAULT), "open file " + path);
}

std::string steady_rule_text(const Options& o) {
  std::ostringstream s;
  s << "plateau = median alpha_s of the largest CV over windows with alpha_s >= half its maximum; candidates: "
       "|alpha_s - plateau| <= "
    << o.steady_tolerance << " plateau and omega finite in every CV; steady = the longest run of candidates less "
    << o.steady_trim << " window(s) at each end";
  return s.str();
}

void fsync_path(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw RunFileError(path + ": cannot open to sync");
  const int rc = ::fsync(fd);
  ::close(fd);
  if (rc != 0) throw RunFileError(path + ": fsync failed");
}

}  // namespace

void write_results(std::int64_t h5_file, const Config& cfg, const Results& r, const RawSeries& raw,
                   const std::string& source, bool store_samples) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  const auto file = static_cast<hid_t>(h5_file);
  // Build the new groups under temporary names, then swap them in: a failure never leaves half a group.
  for (const char* tmp : {"averaging.tmp", "summary.tmp"}) {
    if (exists(file, tmp)) check(H5Ldelete(file, tmp, H5P_DEFAULT), std::string("delete ") + tmp);
  }
  const hsize_t w = r.windows, m = r.cvs;
  {
    Id g = check(H5Gcreate2(file, "averaging.tmp", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), "create /averaging");
    const hid_t a = g.get();
    attr(a, "source", source);
    attr(a, "window", cfg.options.window_s);
    attr_u64(a, "window_steps", r.window_steps);
    attr_u64(a, "sample_every", cfg.options.sample_every);
    attr(a, "time_step", cfg.time_step_s);
    attr(a, "normalization", std::string(to_string(cfg.options.normalization)));
    attr(a, "steady_rule", steady_rule_text(cfg.options));
    attr(a, "steady_tolerance", cfg.options.steady_tolerance);
    attr_u64(a, "steady_trim", cfg.options.steady_trim);
    attr(a, "alpha_s_plateau", r.alpha_plateau);
    attr(a, "centre", std::to_string(cfg.centre_m.x) + " " + std::to_string(cfg.centre_m.y) + " " +
                          std::to_string(cfg.centre_m.z));
    attr(a, "force_on", std::string("big phase (the fixed big particle)"));
    dataset(a, "edge", r.edge_m, {m}, "m", "edge of each cubic CV centred on the big particle");
    dataset(a, "edge_rel", r.edge_rel, {m}, "1", "CV edge / (d_s + d_b)");
    dataset(a, "t_start", r.t_start, {w}, "s", "window start");
    dataset(a, "t_end", r.t_end, {w}, "s", "window end");
    dataset(a, "alpha_s", r.alpha_s, {w, m}, "1", "window-mean small-phase solids fraction in the CV");
    dataset(a, "alpha_b", r.alpha_b, {w, m}, "1", "window-mean big-phase solids fraction in the CV");
    dataset(a, "u_s", r.u_s, {w, m, 3}, "m s-1", "mass-weighted window-mean small-phase velocity");
    dataset(a, "u_b", r.u_b, {w, m, 3}, "m s-1", "mass-weighted window-mean big-phase velocity");
    dataset(a, "F_dem", r.F_dem, {w, m, 3}, "N m-3",
            cfg.options.normalization == ForceNormalization::volume
                ? "DEM momentum transfer rate to the big phase: window-mean force on the big particle / V"
                : "eq. (11) as printed: window-mean force on the big particle / (V <N_bs>)");
    dataset(a, "F_sy", r.F_sy, {w, m, 3}, "N m-3",
            "Syamlal eq. (10) with the window means: K_sb (u_s - u_b), the force on the big phase");
    dataset(a, "omega", r.omega, {w, m}, "1", "omega = <F_DEM> / <F_Sy> along the mean slip direction (eq. 12)");
    dataset(a, "steady", r.steady, {w}, "1", "1 in the quasi-steady period (see attribute steady_rule)");
    dataset(a, "force_mean", r.force_mean_N, {w, 3}, "N", "window-mean net contact force on the big particle");
    dataset(a, "contacts_mean", r.contacts_mean, {w}, "1", "window-mean number of big-small contacts");
    dataset(a, "force_steps", r.force_steps, {w}, "1", "steps summed into the window's force");
    dataset(a, "samples", r.samples, {w}, "1", "CV samples in the window");
  }
  {
    Id g = check(H5Gcreate2(file, "summary.tmp", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), "create /summary");
    const hid_t s = g.get();
    attr(s, "d_s", cfg.mixture.d_s_m);
    attr(s, "d_b", cfg.mixture.d_b_m);
    attr(s, "ratio", cfg.mixture.ratio());
    attr(s, "rho_s", cfg.mixture.rho_s_kg_m3);
    attr(s, "rho_b", cfg.mixture.rho_b_kg_m3);
    attr(s, "restitution", cfg.mixture.restitution);
    attr(s, "friction", cfg.mixture.friction);
    attr(s, "normalization", std::string(to_string(cfg.options.normalization)));
    dataset(s, "omega_mean", r.omega_mean, {m}, "1", "mean omega over the steady windows");
    dataset(s, "omega_sem", r.omega_sem, {m}, "1", "standard error of omega_mean by block averaging");
    dataset(s, "alpha_s_mean", r.alpha_s_mean, {m}, "1", "mean alpha_s in the CV over the steady windows");
    dataset(s, "delta_star", r.delta_star, {m}, "1", "Delta* = CV edge / (d_s + d_b)");
    dataset(s, "steady_windows", r.steady_windows, {m}, "1", "steady windows with a finite omega");
    dataset(s, "sem_block", r.sem_block, {m}, "1", "block length (windows) that gave omega_sem");
  }
  if (store_samples && !raw.sample_step.empty() && !exists(file, "cv_samples")) {
    Id g = check(H5Gcreate2(file, "cv_samples", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), "create /cv_samples");
    const hid_t c = g.get();
    const hsize_t n = raw.sample_step.size();
    attr_u64(c, "sample_every", cfg.options.sample_every);
    std::vector<double> time(n);
    for (std::size_t i = 0; i < n; ++i) time[i] = static_cast<double>(raw.sample_step[i]) * cfg.time_step_s;
    dataset(c, "edge", r.edge_m, {m}, "m", "CV edges of the samples");
    dataset(c, "step", raw.sample_step, {n}, "1", "step after which the sample was taken");
    dataset(c, "time", time, {n}, "s", "");
    const char* names[] = {"volume_s", "mass_s", "momentum_s", "volume_b", "mass_b", "momentum_b"};
    const char* units[] = {"m3", "kg", "kg m s-1", "m3", "kg", "kg m s-1"};
    const std::size_t offset[] = {volume_s, mass_s, px_s, volume_b, mass_b, px_b};
    for (std::size_t f = 0; f < 6; ++f) {
      const std::size_t width = (f == 2 || f == 5) ? 3 : 1;
      std::vector<double> v(n * m * width);
      for (std::size_t i = 0; i < n * m; ++i) {
        for (std::size_t a = 0; a < width; ++a) v[i * width + a] = raw.sample_sums[i * sample_fields + offset[f] + a];
      }
      std::vector<hsize_t> dims{n, m};
      if (width == 3) dims.push_back(3);
      dataset(c, names[f], v, dims, units[f], "sum over the particles of the part inside the CV");
    }
  }
  for (const char* name : {"averaging", "summary"}) {
    if (exists(file, name)) check(H5Ldelete(file, name, H5P_DEFAULT), std::string("delete old /") + name);
  }
  check(H5Lmove(file, "averaging.tmp", file, "averaging", H5P_DEFAULT, H5P_DEFAULT), "rename /averaging");
  check(H5Lmove(file, "summary.tmp", file, "summary", H5P_DEFAULT, H5P_DEFAULT), "rename /summary");
  attr(file, "d_s", cfg.mixture.d_s_m);
  attr(file, "d_b", cfg.mixture.d_b_m);
  attr(file, "ratio", cfg.mixture.ratio());
}

Config config_from_run_file(const std::string& path) {
  Id f = open_file(path, false);
  if (H5Aexists(f.get(), "case_toml") <= 0) throw RunFileError(path + ": no root attribute case_toml (the case text)");
  const std::string text = read_string_attr(f.get(), "case_toml");
  const CaseSpec c = parse_case(text, path + " (case_toml)");
  std::optional<Config> cfg = config_from_case(c, true);
  if (!cfg) throw RunFileError(path + ": the case has no [big] particle and free particles: nothing to average");
  if (H5Aexists(f.get(), "time_step") > 0) cfg->time_step_s = read_double_attr(f.get(), "time_step");
  if (H5Aexists(f.get(), "steps") > 0) cfg->total_steps = read_u64_attr(f.get(), "steps");
  return *cfg;
}

namespace {

std::string text(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

/// How a recomputation's messages name its options: as `ssdrag-dem average`'s flags, as RecomputeOptions'
/// members for a caller of recompute_from_run_file (who has no --window to give), or as read_raw_series'
/// parameters for its direct caller (who has neither).
struct OptionNames {
  std::string window, edges, sample_every, snapshots;
};

OptionNames option_names(OptionNaming naming) {
  switch (naming) {
    case OptionNaming::flags:
      return {"--window", "--edges", "--sample-every", "--source snapshots"};
    case OptionNaming::recompute_options:
      return {"RecomputeOptions::window_s", "RecomputeOptions::edges", "RecomputeOptions::sample_every",
              "RecomputeOptions::source = SampleSource::snapshots"};
    case OptionNaming::read_raw_series_parameters:
      break;
  }
  return {"", "edges_m", "", "source = SampleSource::snapshots"};
}

OptionNaming naming_of(const RecomputeOptions& o) {
  return o.named_as_flags ? OptionNaming::flags : OptionNaming::recompute_options;
}

/// The CV edges given to a recomputation (units of d_s + d_b) refused in the case file's wording
/// (options_from_case_text, config_from_case), named and shown as the caller typed them: "--edges = 0.5,1" or
/// "RecomputeOptions::edges = [0.5, 1]" (validate() would say it in metres, or with a 0-based index).
void check_edges_asked_for(const Config& cfg, const std::string& name, bool flags) {
  const std::vector<double>& edges = cfg.options.edges;
  std::string typed;
  for (const double e : edges) typed += (typed.empty() ? "" : flags ? "," : ", ") + ssdrag::detail::shortest_g(e);
  const std::string where = name + " = " + (flags ? typed : "[" + typed + "]");
  const auto refuse = [](const std::string& why) { throw ssdrag::InvalidArgument("averaging: " + why); };
  if (edges.empty()) refuse(where + ": expected at least one edge > 0 (units of d_s + d_b)");
  for (std::size_t i = 0; i < edges.size(); ++i) {
    if (!(edges[i] > 0.0) || !std::isfinite(edges[i])) {
      refuse(where + ": the edge " + ssdrag::detail::shortest_g(edges[i]) +
             " is outside the allowed range (0, inf) (units of d_s + d_b)");
    }
    if (i > 0 && !(edges[i] > edges[i - 1])) refuse(where + ": must be strictly increasing");
  }
  if (edges.front() * (cfg.mixture.d_s_m + cfg.mixture.d_b_m) < cfg.mixture.d_b_m) {
    refuse(smallest_edge_smaller_than_big(cfg, where));
  }
}

/// "1,1.25,1.5": `list` without its spaces, as --edges takes it.
std::string as_option(std::string list) {
  list.erase(std::remove(list.begin(), list.end(), ' '), list.end());
  return list;
}

/// The CV edge `edge_m` [m] in units of `unit` (d_s + d_b), as text that gives it back when followed: the
/// fewest %g digits (6 to 17) whose value times `unit` is `edge_m` exactly, else the shortest text that reads
/// back as the quotient. %.6g alone gave edges of more digits as a hint that failed again (same_edges wants
/// 1e-9); the quotient's own shortest text would show 1.5 as 1.5000000000000002 when the division rounds.
std::string relative_edge(double edge_m, double unit) {
  const double relative = edge_m / unit;
  char buf[40];
  for (int digits = 6; digits <= 17; ++digits) {
    std::snprintf(buf, sizeof buf, "%.*g", digits, relative);
    if (std::strtod(buf, nullptr) * unit == edge_m) return buf;
  }
  return ssdrag::detail::shortest_round_trip(relative);
}

/// "1, 1.25, 1.5": CV edges [m] in units of d_s + d_b (relative_edge).
std::string relative_edges(const std::vector<double>& edges_m, const Config& cfg) {
  const double unit = cfg.mixture.d_s_m + cfg.mixture.d_b_m;
  std::string out;
  for (const double e : edges_m) out += (out.empty() ? "" : ", ") + relative_edge(e, unit);
  return out;
}

/// "--edges 1,1.25", "RecomputeOptions::edges = [1, 1.25]" or "edges_m = [0.005, 0.00625] m": how to ask for
/// the CV edges `edges_m` [m], in text that reads back as them.
std::string asking_for_edges(const std::vector<double>& edges_m, const Config& cfg, OptionNaming naming) {
  if (naming == OptionNaming::read_raw_series_parameters) {
    std::string metres;
    for (const double e : edges_m) metres += (metres.empty() ? "" : ", ") + ssdrag::detail::shortest_round_trip(e);
    return "edges_m = [" + metres + "] m";
  }
  const std::string relative = relative_edges(edges_m, cfg);
  return naming == OptionNaming::flags ? "--edges " + as_option(relative)
                                       : "RecomputeOptions::edges = [" + relative + "]";
}

/// The CV edges [m] of /cv_samples, or nullopt without them.
std::optional<std::vector<double>> stored_cv_edges(hid_t file) {
  if (!exists(file, "/cv_samples/edge")) return std::nullopt;
  return read(file, "/cv_samples/edge").v;
}

/// `edges_m` are those of /cv_samples (to 1e-9 relative).
bool same_edges(const std::vector<double>& stored, const std::vector<double>& edges_m) {
  if (stored.size() != edges_m.size()) return false;
  for (std::size_t j = 0; j < stored.size(); ++j) {
    if (!(std::abs(stored[j] - edges_m[j]) <= 1e-9 * edges_m[j])) return false;
  }
  return true;
}

}  // namespace

RawSeries read_raw_series(const std::string& path, const Config& cfg, const std::vector<double>& edges_m,
                          SampleSource source, std::string& used, OptionNaming naming) {
  Id f = open_file(path, false);
  const hid_t file = f.get();
  RawSeries raw;
  // Force: interval means stamped with the time of the interval's last step.
  if (!exists(file, "/force/big") || !exists(file, "/force/time")) throw RunFileError(path + ": no /force/big");
  const Array t = read(file, "/force/time");
  const Array big = read(file, "/force/big");
  Array contacts;
  if (exists(file, "/force/contacts")) contacts = read(file, "/force/contacts");
  const std::size_t n = t.v.size();
  if (big.v.size() != 3 * n) throw RunFileError(path + ": /force/big is not [n,3] with n = len(/force/time)");
  std::uint64_t prev = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const auto step = static_cast<std::uint64_t>(std::llround(t.v[i] / cfg.time_step_s));
    if (step <= prev) continue;
    ForceBin b;
    b.last_step = step;
    b.steps = step - prev;
    const auto ns = static_cast<double>(b.steps);
    b.sum_force_N = Vec3{big.v[3 * i], big.v[3 * i + 1], big.v[3 * i + 2]} * ns;
    b.sum_contacts = contacts.v.size() == n ? contacts.v[i] * ns : 0.0;
    raw.force.push_back(b);
    prev = step;
  }
  const std::size_t m = edges_m.size();
  const std::optional<std::vector<double>> stored = source != SampleSource::snapshots ? stored_cv_edges(file) : std::nullopt;
  const bool use_samples = stored && same_edges(*stored, edges_m);
  if (source == SampleSource::samples && !use_samples) {
    const OptionNames names = option_names(naming);
    if (!stored) {
      throw RunFileError(path + ": no /cv_samples (the run was not averaged on the fly): use " + names.snapshots);
    }
    throw RunFileError(path + ": /cv_samples holds the CV edges " + relative_edges(*stored, cfg) +
                       " (x (d_s + d_b)), not the " + relative_edges(edges_m, cfg) + " asked for: give " +
                       asking_for_edges(*stored, cfg, naming) + " for the CV samples, or " + names.snapshots);
  }
  if (use_samples) {
    used = "cv_samples";
    raw.sample_step = read_u64(file, "/cv_samples/step");
    const std::size_t ns = raw.sample_step.size();
    raw.sample_sums.assign(ns * m * sample_fields, 0.0);
    const char* names[] = {"volume_s", "mass_s", "momentum_s", "volume_b", "mass_b", "momentum_b"};
    const std::size_t offset[] = {volume_s, mass_s, px_s, volume_b, mass_b, px_b};
    for (std::size_t k = 0; k < 6; ++k) {
      const std::size_t width = (k == 2 || k == 5) ? 3 : 1;
      const Array a = read(file, std::string("/cv_samples/") + names[k]);
      if (a.v.size() != ns * m * width) throw RunFileError(path + ": /cv_samples/" + names[k] + " has the wrong shape");
      for (std::size_t i = 0; i < ns * m; ++i) {
        for (std::size_t c = 0; c < width; ++c) raw.sample_sums[i * sample_fields + offset[k] + c] = a.v[i * width + c];
      }
    }
    return raw;
  }
  used = "snapshots";
  if (!exists(file, "/snapshots")) throw RunFileError(path + ": no /cv_samples for these edges and no /snapshots");
  const ControlVolumes cvs(cfg.centre_m, edges_m);
  Id g = check(H5Gopen2(file, "/snapshots", H5P_DEFAULT), "open /snapshots");
  H5G_info_t info;
  check(H5Gget_info(g.get(), &info), "list /snapshots");
  std::vector<std::pair<std::uint64_t, std::string>> snaps;
  for (hsize_t i = 0; i < info.nlinks; ++i) {
    char name[256];
    if (H5Lget_name_by_idx(g.get(), ".", H5_INDEX_NAME, H5_ITER_INC, i, name, sizeof name, H5P_DEFAULT) < 0) continue;
    Id sg = check(H5Gopen2(g.get(), name, H5P_DEFAULT), std::string("open /snapshots/") + name);
    std::uint64_t step = 0;
    if (H5Aexists(sg.get(), "step") > 0) {
      step = read_u64_attr(sg.get(), "step");
    } else {
      step = static_cast<std::uint64_t>(std::llround(read_double_attr(sg.get(), "time") / cfg.time_step_s));
    }
    snaps.emplace_back(step, name);
  }
  std::sort(snaps.begin(), snaps.end());
  std::vector<double> out(m * sample_fields);
  for (const auto& [step, name] : snaps) {
    Id sg = check(H5Gopen2(g.get(), name.c_str(), H5P_DEFAULT), "open /snapshots/" + name);
    const Array pos = read(sg.get(), "position"), vel = read(sg.get(), "velocity");
    const Array d = read(sg.get(), "diameter"), rho = read(sg.get(), "density");
    const std::vector<std::uint8_t> fixed = read_u8(sg.get(), "fixed");
    const std::size_t np = d.v.size();
    if (pos.v.size() != 3 * np || vel.v.size() != 3 * np || rho.v.size() != np || fixed.size() != np) {
      throw RunFileError(path + ": /snapshots/" + name + " has arrays of different lengths");
    }
    std::vector<Vec3> p(np), v(np);
    for (std::size_t i = 0; i < np; ++i) {
      p[i] = {pos.v[3 * i], pos.v[3 * i + 1], pos.v[3 * i + 2]};
      v[i] = {vel.v[3 * i], vel.v[3 * i + 1], vel.v[3 * i + 2]};
    }
    std::fill(out.begin(), out.end(), 0.0);
    cvs.accumulate(p, v, d.v, rho.v, fixed, out);
    raw.sample_step.push_back(step);
    raw.sample_sums.insert(raw.sample_sums.end(), out.begin(), out.end());
  }
  return raw;
}

RecomputeReport recompute_from_run_file(const std::string& path, const RecomputeOptions& o) {
  // Where the result goes, checked before any work: a directory was found only at the final rename, and a
  // device (-o /dev/null) or a link (the run file itself through a link) was replaced by the file.
  // A file its user may not write is refused too (output_target); in place (no -o, or -o naming the run file
  // itself) the refusal says how to keep the run file and still average it.
  const std::string requested = o.output.empty() ? path : o.output;
  const ssdrag::detail::OutputTarget target = ssdrag::detail::output_target(requested);
  if (!target.refusal.empty()) {
    std::error_code same_ec;
    const bool in_place = o.output.empty() || std::filesystem::equivalent(target.path, path, same_ec);
    throw ssdrag::InvalidArgument((o.output.empty() ? "" : "-o/--output: ") + requested + " " + target.refusal +
                                  (in_place && target.not_writable ? " (averaging in place: give -o OUT.h5)" : ""));
  }
  RecomputeReport rep;
  Config cfg = config_from_run_file(path);
  if (o.window_s) cfg.options.window_s = *o.window_s;
  if (o.edges) cfg.options.edges = *o.edges;
  if (o.normalization) cfg.options.normalization = *o.normalization;
  if (o.steady_tolerance) cfg.options.steady_tolerance = *o.steady_tolerance;
  if (o.steady_trim) cfg.options.steady_trim = *o.steady_trim;
  if (o.block_min) cfg.options.block_min = *o.block_min;
  std::uint64_t stored_every = cfg.options.sample_every;
  std::optional<std::vector<double>> stored_edges;
  {
    Id f = open_file(path, false);
    if (exists(f.get(), "/cv_samples") ) {
      Id g = check(H5Gopen2(f.get(), "/cv_samples", H5P_DEFAULT), "open /cv_samples");
      if (H5Aexists(g.get(), "sample_every") > 0) stored_every = read_u64_attr(g.get(), "sample_every");
      stored_edges = stored_cv_edges(f.get());
    }
  }
  cfg.options.sample_every = o.sample_every.value_or(stored_every);
  const OptionNames names = option_names(naming_of(o));
  if (o.edges) check_edges_asked_for(cfg, names.edges, o.named_as_flags);
  validate(cfg);
  // Without a window asked for, the run file's own window (its case's averaging.window) is the one refused.
  const std::string window_name = o.window_s ? names.window : "the run's averaging.window";
  if (cfg.options.window_s < cfg.time_step_s * (1.0 - 1e-9)) {  // would be rounded up to one-step windows
    throw ssdrag::InvalidArgument("averaging: " + window_name + " = " + text(cfg.options.window_s) +
                                  " s is shorter than one time step of the run in " + path + " (" +
                                  text(cfg.time_step_s) + " s): allowed range >= " + text(cfg.time_step_s) +
                                  " s (windows are whole time steps)");
  }
  if (cfg.window_count() == 0) {  // nothing to average: an error, not a file of NaN
    throw ssdrag::InvalidArgument("averaging: " + window_longer_than_run(cfg, window_name, " in " + path, names.window));
  }
  const std::vector<double> edges = cfg.edges_m();
  RawSeries raw = read_raw_series(path, cfg, edges, o.source, rep.source, naming_of(o));
  // Stored CV samples can be thinned, not made: a multiple of their interval, at most one window apart.
  const auto allowed_every = [&] {
    const std::string k = std::to_string(stored_every), n = std::to_string(cfg.window_steps());
    if (stored_every <= cfg.window_steps()) {
      return "allowed range [1, " + n + "] steps, a multiple of the stored interval " + k;
    }
    return "no multiple of the stored interval " + k + " steps fits in one window (" + n + " steps): choose " +
           names.window + " >= " + k + " steps (" + text(static_cast<double>(stored_every) * cfg.time_step_s) +
           " s), or " + names.snapshots;
  };
  if (rep.source == "cv_samples" && o.sample_every && *o.sample_every != stored_every) {
    if (*o.sample_every % stored_every != 0) {
      throw ssdrag::InvalidArgument("averaging: " + names.sample_every + " = " + std::to_string(*o.sample_every) +
                                    " steps is not a multiple of the stored interval " + std::to_string(stored_every) +
                                    " steps of /cv_samples: " + allowed_every());
    }
    RawSeries thin;
    thin.force = raw.force;
    const std::size_t width = edges.size() * sample_fields;
    for (std::size_t i = 0; i < raw.sample_step.size(); ++i) {
      if (raw.sample_step[i] % *o.sample_every != 0) continue;
      thin.sample_step.push_back(raw.sample_step[i]);
      thin.sample_sums.insert(thin.sample_sums.end(), raw.sample_sums.begin() + static_cast<std::ptrdiff_t>(i * width),
                              raw.sample_sums.begin() + static_cast<std::ptrdiff_t>((i + 1) * width));
    }
    raw = std::move(thin);
  }
  if (rep.source == "cv_samples" && cfg.options.sample_every > cfg.window_steps()) {
    throw ssdrag::InvalidArgument(
        "averaging: " + sample_every_longer_than_window(
                            cfg, o.sample_every ? names.sample_every : "the run's averaging.sample_every", window_name,
                            allowed_every()));
  }
  // The automatic choice fell back to the snapshots because /cv_samples holds other edges.
  const bool fell_back = rep.source == "snapshots" && o.source == SampleSource::automatic && stored_edges &&
                         !same_edges(*stored_edges, edges);
  if (fell_back) {
    rep.notes.push_back("the CV edges asked for (" + relative_edges(edges, cfg) + ") differ from those of /cv_samples (" +
                        relative_edges(*stored_edges, cfg) + "): the CV fields come from the " +
                        std::to_string(raw.sample_step.size()) + " snapshots instead");
  }
  if (rep.source == "snapshots") cfg.options.sample_every = 0;  // recorded as 0: the snapshots' instants
  rep.samples = raw.sample_step.size();
  Config compute_cfg = cfg;
  rep.results = compute(compute_cfg, edges, raw);
  if (rep.source == "snapshots" && rep.samples < 2 * rep.results.windows) {
    rep.notes.push_back("only " + std::to_string(rep.samples) + " snapshots for " +
                        std::to_string(rep.results.windows) +
                        " windows: most windows have no CV sample (NaN); store more snapshots or run with the "
                        "on-the-fly averaging");
  }
  if (o.refuse_fallback_without_omega && fell_back &&
      std::none_of(rep.results.omega_mean.begin(), rep.results.omega_mean.end(), [](double w) { return std::isfinite(w); })) {
    std::size_t with_sample = 0;
    for (const std::uint64_t n : rep.results.samples) with_sample += n > 0 ? 1 : 0;
    throw ssdrag::InvalidArgument(
        "averaging: the CV edges asked for (" + relative_edges(edges, cfg) + ") are not those of /cv_samples (" +
        relative_edges(*stored_edges, cfg) + "), and the " + std::to_string(rep.samples) + " snapshots of " + path +
        " give no CV a finite omega (steady mean) either: " + std::to_string(with_sample) + " of " +
        std::to_string(rep.results.windows) + " windows hold a snapshot, the steady mean needs at least 2 steady "
        "windows with a finite omega; give " + asking_for_edges(*stored_edges, cfg, naming_of(o)) +
        " to use /cv_samples (" + names.snapshots + " gives the per-window values)");
  }
  std::uint64_t incomplete = 0;
  for (const std::uint64_t s : rep.results.force_steps) incomplete += s != rep.results.window_steps ? 1 : 0;
  if (incomplete > 0) {
    rep.notes.push_back(std::to_string(incomplete) + " window(s) do not hold exactly N_t force steps (window not a "
                        "multiple of the force interval?)");
  }
  const std::string out = target.path.string();
  const std::string tmp = out + ".averaging-tmp";
  std::error_code ec;
  // Missing directories of -o are made, as ssdrag-dem run makes those of its run file.
  const std::filesystem::path parent = std::filesystem::path(out).parent_path();
  if (!parent.empty()) {
    std::filesystem::create_directories(parent, ec);
    if (ec) throw RunFileError(out + ": cannot create its directory " + parent.string() + ": " + ec.message());
  }
  std::filesystem::copy_file(path, tmp, std::filesystem::copy_options::overwrite_existing, ec);
  if (ec) throw RunFileError(out + ": cannot write it (copying " + path + " to " + tmp + "): " + ec.message());
  // the copy has the run file's permissions: a read-only run file averaged into -o must still be writable here
  std::filesystem::permissions(tmp, std::filesystem::perms::owner_write, std::filesystem::perm_options::add, ec);
  try {
    {
      Id f = open_file(tmp, true);
      write_results(f.get(), cfg, rep.results, raw, "recomputed from " + rep.source, false);
      check(H5Fflush(f.get(), H5F_SCOPE_GLOBAL), "flush " + tmp);
    }
    fsync_path(tmp);
    std::filesystem::rename(tmp, out);
  } catch (...) {
    std::filesystem::remove(tmp, ec);
    throw;
  }
  rep.config = cfg;
  return rep;
}

}  // namespace ssdrag::dem::averaging


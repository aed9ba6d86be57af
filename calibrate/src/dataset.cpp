#include "calibrate/dataset.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "calibrate/error.hpp"

namespace ssdrag::calibrate {
namespace {

std::string number(double v) {
  std::ostringstream os;
  os.precision(6);
  os << v;
  return os.str();
}

std::string point_name(const RunData& run, std::size_t edge) {
  return run.path + " (edge " + std::to_string(edge) + ", L = " + number(run.edge_m[edge]) +
         " m, Delta* = " + number(run.delta_star(edge)) + ")";
}

}  // namespace

bool same_ratio(double a, double b) { return std::abs(a - b) <= 1.0e-6 * std::max(std::abs(a), std::abs(b)); }

std::string Dataset::describe(const DataPoint& p) const { return point_name(runs[p.run], p.edge); }

std::vector<std::string> Dataset::provenance_runs() const {
  std::vector<std::string> out;
  out.reserve(runs.size());
  for (const RunData& r : runs) out.push_back(r.path + " " + r.case_hash);
  return out;
}

std::vector<std::string> Dataset::materials() const {
  std::vector<std::string> out;
  if (std::all_of(runs.begin(), runs.end(), [](const RunData& r) { return r.materials.empty(); })) return out;
  for (const RunData& r : runs) {
    const std::string m = material_description(r);
    if (std::find(out.begin(), out.end(), m) == out.end()) out.push_back(m);
  }
  return out;
}

std::vector<double> Dataset::ratios() const {
  std::vector<double> out;
  for (const DataPoint& p : points) {
    if (std::none_of(out.begin(), out.end(), [&](double r) { return same_ratio(r, p.x.ratio); })) {
      out.push_back(p.x.ratio);
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

ValidityBox Dataset::range() const {
  ValidityBox box;
  if (points.empty()) return box;
  box.delta_star = {1.0e300, -1.0e300};
  box.ratio = {1.0e300, -1.0e300};
  box.alpha_s = {1.0e300, -1.0e300};
  for (const DataPoint& p : points) {
    box.delta_star = {std::min(box.delta_star[0], p.x.delta_star), std::max(box.delta_star[1], p.x.delta_star)};
    box.ratio = {std::min(box.ratio[0], p.x.ratio), std::max(box.ratio[1], p.x.ratio)};
    box.alpha_s = {std::min(box.alpha_s[0], p.x.alpha_s), std::max(box.alpha_s[1], p.x.alpha_s)};
  }
  return box;
}

Dataset build_dataset(std::vector<RunData> runs, const ExclusionRules& rules) {
  Dataset ds;
  // Whole-run rules first.
  for (RunData& run : runs) {
    std::string reason;
    for (const std::string& pattern : rules.runs) {
      if (!pattern.empty() && run.path.find(pattern) != std::string::npos) {
        reason = "run excluded by name pattern '" + pattern + "'";
        break;
      }
    }
    if (reason.empty()) {
      for (double r : rules.ratios) {
        if (same_ratio(r, run.ratio())) {
          reason = "run excluded by size ratio r = " + number(run.ratio());
          break;
        }
      }
    }
    if (!reason.empty()) {
      ds.exclusions.push_back({run.path, std::nullopt, 0.0, reason});
      continue;
    }
    ds.runs.push_back(std::move(run));
  }
  if (ds.runs.empty()) throw DataError("no run left after the exclusion rules (" + std::to_string(runs.size()) + " given)");

  if (rules.require_same_materials) {
    const RunData& first = ds.runs.front();
    for (const RunData& run : ds.runs) {
      if (run.materials != first.materials) {
        throw DataError("runs have different materials and the fit spec forbids it (require_same_materials): " +
                        first.path + " has '" + first.materials + "', " + run.path + " has '" + run.materials +
                        "' (use --allow-mixed-materials or require_same_materials = false)");
      }
    }
  }

  for (std::size_t ri = 0; ri < ds.runs.size(); ++ri) {
    const RunData& run = ds.runs[ri];
    if (rules.max_edge_over_stream_width && !run.stream_width_m) {
      ds.notes.push_back(run.path + ": max_edge_over_stream_width not applied (no [stream].width in its case text)");
    }
    std::vector<std::size_t> steady;
    for (std::size_t w = 0; w < run.windows(); ++w) {
      if (run.steady[w] != 0) steady.push_back(w);
    }
    if (steady.size() < std::max<std::size_t>(rules.min_steady_windows, 1)) {
      throw DataError(run.path + ": " + std::to_string(steady.size()) + " steady windows (of " +
                      std::to_string(run.windows()) + "), at least " +
                      std::to_string(std::max<std::size_t>(rules.min_steady_windows, 1)) +
                      " needed; check /averaging/steady and the quasi-steady detection of the run");
    }
    const double ratio = run.ratio();
    if (!(ratio >= 1.0)) {
      throw DataError(run.path + ": size ratio r = d_b/d_s = " + number(ratio) + " is below 1 (d_s = " +
                      number(run.d_small_m) + " m, d_b = " + number(run.d_big_m) + " m)");
    }
    for (std::size_t e = 0; e < run.edges(); ++e) {
      const double dstar = run.delta_star(e);
      const double alpha = run.alpha_s_mean[e];
      const double omega = run.omega_mean[e];
      const double sem = run.omega_sem[e];
      auto exclude = [&](const std::string& why) { ds.exclusions.push_back({run.path, e, dstar, why}); };
      if (rules.delta_star_min && dstar < *rules.delta_star_min) {
        exclude("Delta* = " + number(dstar) + " below delta_star_min = " + number(*rules.delta_star_min));
        continue;
      }
      if (rules.delta_star_max && dstar > *rules.delta_star_max) {
        exclude("Delta* = " + number(dstar) + " above delta_star_max = " + number(*rules.delta_star_max));
        continue;
      }
      if (rules.alpha_s_min && alpha < *rules.alpha_s_min) {
        exclude("<alpha_s> = " + number(alpha) + " below alpha_s_min = " + number(*rules.alpha_s_min));
        continue;
      }
      if (rules.alpha_s_max && alpha > *rules.alpha_s_max) {
        exclude("<alpha_s> = " + number(alpha) + " above alpha_s_max = " + number(*rules.alpha_s_max));
        continue;
      }
      if (rules.max_edge_over_stream_width && run.stream_width_m &&
          run.edge_m[e] > *rules.max_edge_over_stream_width * *run.stream_width_m) {
        exclude("CV edge L = " + number(run.edge_m[e]) + " m above max_edge_over_stream_width = " +
                number(*rules.max_edge_over_stream_width) + " x the stream width " + number(*run.stream_width_m) +
                " m (the CV is not filled by the stream)");
        continue;
      }
      if (rules.max_relative_sem && std::isfinite(omega) && omega > 0.0 && sem / omega > *rules.max_relative_sem) {
        exclude("sem/omega = " + number(sem / omega) + " above max_relative_sem = " + number(*rules.max_relative_sem));
        continue;
      }
      const std::string where = point_name(run, e);
      std::string invalid;
      if (!std::isfinite(dstar) || !(dstar > 0.0)) {
        invalid = where + ": Delta* must be positive and finite";
      } else if (!std::isfinite(omega) || !(omega > 0.0)) {
        invalid = where + ": /summary/omega_mean = " + number(omega) + " is not a positive finite number";
      } else if (!std::isfinite(sem) || !(sem > 0.0)) {
        invalid = where + ": /summary/omega_sem = " + number(sem) +
                  " is not a positive finite number (the fit weights are 1/sem^2)";
      } else if (!std::isfinite(alpha) || alpha < 0.0 || alpha >= 1.0) {
        invalid = where + ": /summary/alpha_s_mean = " + number(alpha) + " is outside [0, 1)";
      } else {
        for (std::size_t w : steady) {
          const double v = run.omega[w * run.edges() + e];
          if (!std::isfinite(v)) {
            invalid = where + ": steady window " + std::to_string(w) + " has omega = " + number(v) +
                      " (/averaging/omega)";
            break;
          }
        }
      }
      if (!invalid.empty()) {
        if (!rules.skip_invalid_points) throw DataError(invalid);
        exclude("invalid point (skip_invalid_points): " + invalid);
        continue;
      }
      double sem_used = sem;
      if (rules.sem_floor_relative && sem < *rules.sem_floor_relative * omega) {
        sem_used = *rules.sem_floor_relative * omega;
        ds.adjustments.push_back({run.path, e, dstar,
                                  "sem raised from " + number(sem) + " to " + number(sem_used) +
                                      " (sem_floor_relative = " + number(*rules.sem_floor_relative) + ")"});
      }
      DataPoint p;
      p.run = ri;
      p.edge = e;
      p.x = {dstar, ratio, alpha};
      p.omega = omega;
      p.sem = sem_used;
      p.sem_measured = sem;
      p.window_omega.reserve(steady.size());
      for (std::size_t w : steady) p.window_omega.push_back(run.omega[w * run.edges() + e]);
      ds.points.push_back(std::move(p));
    }
  }
  if (ds.points.empty()) throw DataError("no data point left after the exclusion rules");
  return ds;
}

Dataset load_dataset(const std::vector<std::string>& paths, const ExclusionRules& rules) {
  std::vector<RunData> runs;
  runs.reserve(paths.size());
  for (const std::string& p : paths) runs.push_back(read_run_file(p));
  return build_dataset(std::move(runs), rules);
}

}  // namespace ssdrag::calibrate

// Runs a case file's DEM for a given number of steps with the fast or the reference engine and prints one
// line of key=value results: particles, steps, wall time, ns per particle-step, the mean force on the first
// fixed particle over all steps (z and |F|), contact-steps, removed count, and fast-path counters. Used by
// tools/bench_dem_vs_liggghts.sh (issue 6). No output files: this measures the engine alone.
//   bench_dem_fast_case CASE.toml [--steps N | --fraction F] [--engine fast|reference] [--threads T]
//                       [--report-every K]   (fast engine: counters to stderr every K steps)
//   bench_dem_fast_case CASE.toml [--steps N | --fraction F] --split-report x|y
//     (no timing: how a split of the stream by the plane through the big sphere normal to x or y would cut
//     the fast engine's pair graph at every epoch build -- data for a two-engine spatial split)
//   bench_dem_fast_case CASE.toml [--steps N | --fraction F] --split-bound x|y [--repeat R]
//     (the ceiling of such a split on this machine: the whole case on one thread, then its two halves as two
//     independent engines on two threads at once, then each half alone; cross-half contacts are ignored, so
//     this is work and memory traffic, not physics)
//   bench_dem_fast_case CASE.toml [--steps N | --fraction F] --liggghts-deck DIR
// (--fraction F: F times the case's own step count; neither: the full case)
// The second form writes DIR/in.deck and DIR/data.lmp: a LIGGGHTS 3.8 deck of the same case from the very
// same initial state (every particle's position and velocity, from build_case), `model hertz tangential
// history`, the big sphere held by `fix freeze`, its force averaged over all N steps into DIR/force.txt
// (see ../shared/reference/liggghts-notes.md).
//   --liggghts-cv K (with --liggghts-deck): also dump every K steps the particles of a box around the big
//   sphere that holds the case's largest averaging CV (DIR/cv/d.<step>.txt), and average the force on the
//   big sphere over every K steps (DIR/force_every.txt); tools/liggghts_to_run.py turns them
//   into a run file that `ssdrag-dem average` reads (omega per CV from LIGGGHTS).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <unordered_map>
#include <vector>

#include "dem/case/build_case.hpp"
#include "dem/case/case_file.hpp"
#include "dem/fast/fast_simulation.hpp"
#include "dem/simulation.hpp"

namespace {

using namespace ssdrag::dem;

template <class Engine>
int run(const BuiltCase& bc, std::uint64_t steps, const char* name, std::uint64_t report_every) {
  const auto t0 = std::chrono::steady_clock::now();
  Engine sim(bc.setup);
  const auto t1 = std::chrono::steady_clock::now();
  double sum_fz = 0.0, sum_fx = 0.0, sum_fy = 0.0;
  std::uint64_t contact_steps = 0;
  for (std::uint64_t k = 0; k < steps; ++k) {
    sim.step();
    const Vec3 f = sim.fixed_force_N(0);
    sum_fx += f.x; sum_fy += f.y; sum_fz += f.z;
    contact_steps += sim.fixed_contacts(0);
    if constexpr (std::is_same_v<Engine, fast::FastSimulation>) {
      if (report_every > 0 && (k + 1) % report_every == 0) {
        const auto st = sim.stats();
        const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
        std::fprintf(stderr, "step=%llu wall_s=%.3f alive=%zu cruisers=%zu non_cruisers=%zu active=%zu pairs=%zu "
                     "epochs=%llu promotions=%llu\n", static_cast<unsigned long long>(k + 1), t,
                     sim.particle_count(), st.cruisers, st.non_cruisers, st.active, st.pairs,
                     static_cast<unsigned long long>(st.epochs), static_cast<unsigned long long>(st.promotions));
      }
    }
  }
  const auto t2 = std::chrono::steady_clock::now();
  const double wall = std::chrono::duration<double>(t2 - t0).count();
  const double run_s = std::chrono::duration<double>(t2 - t1).count();
  const double n = static_cast<double>(bc.setup.particles.size());
  const double ps = n * static_cast<double>(steps);
  std::printf("engine=%s threads=%d particles=%zu steps=%llu wall_s=%.3f setup_s=%.3f ns_per_particle_step=%.4f "
              "mean_fx_N=%.9e mean_fy_N=%.9e mean_fz_N=%.9e contact_steps=%llu removed=%llu",
              name, bc.setup.threads, bc.setup.particles.size(), static_cast<unsigned long long>(steps), wall,
              std::chrono::duration<double>(t1 - t0).count(), 1e9 * run_s / ps,
              sum_fx / static_cast<double>(steps), sum_fy / static_cast<double>(steps),
              sum_fz / static_cast<double>(steps), static_cast<unsigned long long>(contact_steps),
              static_cast<unsigned long long>(sim.removed_count()));
  if constexpr (std::is_same_v<Engine, fast::FastSimulation>) {
    const auto st = sim.stats();
    std::printf(" epochs=%llu regrids=%llu active_frac=%.5f pairs_per_step=%.1f caught_up_frac=%.4f"
                " builds_ahead=%llu ahead_helped=%llu promotions=%llu reheats=%llu rereferences=%llu"
                " exit_activations=%llu pair_wakes=%llu",
                static_cast<unsigned long long>(st.epochs), static_cast<unsigned long long>(st.regrids),
                static_cast<double>(st.active_steps) / ps,
                static_cast<double>(st.pair_steps) / static_cast<double>(steps),
                static_cast<double>(st.caught_up_steps) / ps, static_cast<unsigned long long>(st.builds_ahead),
                static_cast<unsigned long long>(st.ahead_helped),
                static_cast<unsigned long long>(st.promotions), static_cast<unsigned long long>(st.reheats),
                static_cast<unsigned long long>(st.rereferences),
                static_cast<unsigned long long>(st.exit_activations),
                static_cast<unsigned long long>(st.pair_wakes));
  }
  std::printf("\n");
  return 0;
}

int write_liggghts_deck(const BuiltCase& bc, const CaseSpec& spec, std::uint64_t steps, const std::string& dir,
                        std::uint64_t cv_every) {
  const SimulationSetup& s = bc.setup;
  if (s.materials.size() != 1) {
    std::fprintf(stderr, "liggghts deck: one material only\n");
    return 2;
  }
  const Material& m = s.materials[0];
  const PairContact& c = s.pair_contact[0];
  double d_min = 1e300;
  for (const auto& p : s.particles) d_min = std::min(d_min, p.diameter_m);
  // The deck's directory and the CV dumps' cv/ under it (LIGGGHTS does not create directories).
  std::error_code ec;
  std::filesystem::create_directories(std::filesystem::path(dir) / "cv", ec);
  if (ec) {
    std::fprintf(stderr, "liggghts deck: cannot create %s/cv: %s\n", dir.c_str(), ec.message().c_str());
    return 2;
  }
  {
    std::ofstream out(dir + "/data.lmp");
    if (!out) {
      std::fprintf(stderr, "liggghts deck: cannot write %s/data.lmp\n", dir.c_str());
      return 2;
    }
    out.precision(17);
    out << "LIGGGHTS data file from ssdrag build_case\n\n" << s.particles.size() << " atoms\n2 atom types\n\n";
    out << s.bounds.lo.x << " " << s.bounds.hi.x << " xlo xhi\n" << s.bounds.lo.y << " " << s.bounds.hi.y
        << " ylo yhi\n" << s.bounds.lo.z << " " << s.bounds.hi.z << " zlo zhi\n\nAtoms\n\n";
    for (std::size_t k = 0; k < s.particles.size(); ++k) {
      const ParticleInit& p = s.particles[k];
      out << k + 1 << " " << (p.fixed ? 1 : 2) << " " << p.diameter_m << " " << m.density_kg_m3 << " "
          << p.position_m.x << " " << p.position_m.y << " " << p.position_m.z << "\n";
    }
    out << "\nVelocities\n\n";
    for (std::size_t k = 0; k < s.particles.size(); ++k) {
      const ParticleInit& p = s.particles[k];
      out << k + 1 << " " << p.velocity_m_s.x << " " << p.velocity_m_s.y << " " << p.velocity_m_s.z << " "
          << p.angular_velocity_rad_s.x << " " << p.angular_velocity_rad_s.y << " " << p.angular_velocity_rad_s.z
          << "\n";
    }
  }
  std::ofstream in(dir + "/in.deck");
  if (!in) {
    std::fprintf(stderr, "liggghts deck: cannot write %s/in.deck\n", dir.c_str());
    return 2;
  }
  in.precision(17);
  in << "# generated by bench_dem_fast_case from the same build_case as ssdrag's engines\n"
     << "atom_style granular\natom_modify map array\nboundary f f f\nnewton off\ncommunicate single vel yes\n"
     << "units si\nread_data data.lmp\n"
     << "neighbor " << 0.25 * d_min << " bin\nneigh_modify delay 0\n"
     << "fix m1 all property/global youngsModulus peratomtype " << m.youngs_modulus_Pa << " " << m.youngs_modulus_Pa << "\n"
     << "fix m2 all property/global poissonsRatio peratomtype " << m.poisson_ratio << " " << m.poisson_ratio << "\n"
     << "fix m3 all property/global coefficientRestitution peratomtypepair 2 " << c.restitution << " "
     << c.restitution << " " << c.restitution << " " << c.restitution << "\n"
     << "fix m4 all property/global coefficientFriction peratomtypepair 2 " << c.friction << " " << c.friction
     << " " << c.friction << " " << c.friction << "\n"
     << "pair_style gran model hertz tangential history\npair_coeff * *\n"
     << "timestep " << s.time_step_s << "\n"
     << "group big type 1\ngroup small type 2\n"
     << "fix integr small nve/sphere\nfix fr big freeze\n"
     << "fix avef all ave/time 1 " << steps << " " << steps << " f_fr[1] f_fr[2] f_fr[3] file force.txt\n";
  if (cv_every > 0) {
    // The box: the largest CV (edges in d_s + d_b) around the big sphere, grown by one small diameter so
    // that every particle cut by a CV face is in the dump.
    const ParticleInit* big = nullptr;
    for (const auto& p : s.particles) if (p.fixed) { big = &p; break; }
    if (big == nullptr || !spec.averaging || spec.averaging->edges.empty()) {
      std::fprintf(stderr, "--liggghts-cv: the case needs a fixed big particle and [averaging] edges\n");
      return 2;
    }
    const double half = 0.5 * spec.averaging->edges.back() * (d_min + big->diameter_m) + d_min;
    const Vec3 o = big->position_m;
    in << "region cvbox block " << o.x - half << " " << o.x + half << " " << o.y - half << " " << o.y + half << " "
       << o.z - half << " " << o.z + half << " units box\n"
       // No contact count: compute contact/atom would rebuild a neighbour list every step (3x the run time).
       << "fix avecv all ave/time 1 " << cv_every << " " << cv_every << " f_fr[1] f_fr[2] f_fr[3] file force_every.txt\n"
       << "dump cvd all custom " << cv_every << " cv/d.*.txt id type radius x y z vx vy vz omegax omegay omegaz\n"
       << "dump_modify cvd region cvbox sort id\n";
  }
  in
     << "thermo 10000\nthermo_modify lost ignore norm no\n"
     << "run " << steps << "\n";
  return 0;
}

/// --split-report AXIS: how a split of the stream by the plane through the first fixed particle normal to AXIS
/// (x or y) would cut the epoch pair graph. At every build: the components of the listed pairs (hot and cold;
/// pairs with fixed particles do not connect: a fixed particle transmits nothing), their members' sides,
/// the components with members on both sides (each would be integrated by both halves), the sides' shares.
int split_report(const BuiltCase& bc, std::uint64_t steps, int axis) {
  fast::FastSimulation sim(bc.setup);
  std::unordered_map<std::uint64_t, bool> fixed;
  double plane = 0.0;
  bool have_plane = false;
  for (const auto& q : bc.setup.particles) {
    if (!q.fixed) continue;
    fixed[q.id] = true;
    if (!have_plane) plane = axis == 0 ? q.position_m.x : q.position_m.y;
    have_plane = true;
  }
  std::uint64_t builds = 0, spanning_builds = 0, members = 0, redundant = 0, left = 0, hot_members = 0;
  std::uint64_t largest_spanning = 0;
  std::uint64_t last_epochs = ~std::uint64_t{0};
  std::unordered_map<std::uint64_t, std::uint32_t> index;
  std::vector<std::uint32_t> parent;
  std::vector<double> coord;
  std::vector<std::uint8_t> hot;
  const auto find = [&](std::uint32_t i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  };
  // Mid-epoch pair additions (promotions, re-references) that no half could take: a new pair between two
  // particles that, at the build, belonged to different halves only (neither in a component across the
  // plane). Each would force the epoch to be redone merged; `first_conflict_steps` sums how far into the
  // epoch the first one came (the work a redo would throw away).
  std::unordered_map<std::uint64_t, std::uint8_t> owners;  // id -> bit 0 left half, bit 1 right half
  std::unordered_map<std::uint64_t, bool> listed;          // pair keys listed at the build
  std::uint64_t conflict_epochs = 0, first_conflict_steps = 0, epoch_start = 0, epoch_steps_total = 0;
  bool conflict = false;
  std::uint64_t last_partial = 0;
  const auto pair_key = [](std::uint64_t a, std::uint64_t b) { return std::min(a, b) * 0x100000000ULL + std::max(a, b); };
  const auto side_bits = [&](const Vec3& x) -> std::uint8_t { return (axis == 0 ? x.x : x.y) < plane ? 1 : 2; };
  for (std::uint64_t k = 0; k <= steps; ++k) {
    if (k > 0) sim.step();
    const fast::FastStats st = sim.stats();
    const std::uint64_t e = st.epochs;
    const std::uint64_t partial = st.promotions + st.rereferences;
    if (e == last_epochs) {
      if (partial != last_partial && !conflict) {
        for (const fast::ListedPair& lp : sim.listed_pairs()) {
          if (fixed.count(lp.id_a) != 0 || fixed.count(lp.id_b) != 0) continue;
          if (listed.count(pair_key(lp.id_a, lp.id_b)) != 0) continue;
          const auto oa = owners.find(lp.id_a), ob = owners.find(lp.id_b);
          const std::uint8_t a = oa != owners.end() ? oa->second : side_bits(lp.position_a_m);
          const std::uint8_t b = ob != owners.end() ? ob->second : side_bits(lp.position_b_m);
          if ((a & b) == 0) {
            conflict = true;
            ++conflict_epochs;
            first_conflict_steps += k - epoch_start;
            break;
          }
        }
      }
      last_partial = partial;
      continue;
    }
    if (builds > 0) epoch_steps_total += k - epoch_start;
    last_epochs = e;
    last_partial = partial;
    epoch_start = k;
    conflict = false;
    ++builds;
    index.clear(); parent.clear(); coord.clear(); hot.clear();
    const auto node = [&](std::uint64_t id, const Vec3& x, bool h) {
      const auto [it, fresh] = index.try_emplace(id, static_cast<std::uint32_t>(parent.size()));
      if (fresh) { parent.push_back(it->second); coord.push_back(axis == 0 ? x.x : x.y); hot.push_back(0); }
      if (h) hot[it->second] = 1;
      return it->second;
    };
    owners.clear();
    listed.clear();
    for (const fast::ListedPair& lp : sim.listed_pairs()) {
      const bool fa = fixed.count(lp.id_a) != 0, fb = fixed.count(lp.id_b) != 0;
      listed[pair_key(lp.id_a, lp.id_b)] = true;
      if (fa && fb) continue;
      if (fa || fb) { node(fa ? lp.id_b : lp.id_a, fa ? lp.position_b_m : lp.position_a_m, lp.hot); continue; }
      const std::uint32_t a = node(lp.id_a, lp.position_a_m, lp.hot), b = node(lp.id_b, lp.position_b_m, lp.hot);
      parent[find(a)] = find(b);
    }
    const std::size_t n = parent.size();
    std::vector<std::uint8_t> sides(n, 0);  // per root: bit 0 left member, bit 1 right member
    std::vector<std::uint32_t> size(n, 0);
    for (std::uint32_t i = 0; i < n; ++i) {
      const std::uint32_t r = find(i);
      sides[r] = static_cast<std::uint8_t>(sides[r] | (coord[i] < plane ? 1 : 2));
      ++size[r];
      left += coord[i] < plane ? 1 : 0;
      hot_members += hot[i];
    }
    for (const auto& [id, i] : index) {
      owners[id] = sides[find(i)] == 3 ? 3 : (coord[i] < plane ? 1 : 2);
    }
    bool any = false;
    for (std::uint32_t i = 0; i < n; ++i) {
      if (find(i) != i || sides[i] != 3) continue;
      any = true;
      redundant += size[i];
      largest_spanning = std::max<std::uint64_t>(largest_spanning, size[i]);
    }
    members += n;
    spanning_builds += any ? 1 : 0;
  }
  const auto frac = [](std::uint64_t a, std::uint64_t b) { return b > 0 ? static_cast<double>(a) / static_cast<double>(b) : 0.0; };
  std::printf("split_axis=%c plane_m=%.6e builds=%llu members_per_build=%.1f hot_member_frac=%.4f "
              "builds_with_spanning_component=%.4f redundant_member_frac=%.5f largest_spanning_component=%llu "
              "left_member_frac=%.4f epochs_with_cross_half_addition=%.4f mean_steps_to_it=%.1f mean_epoch_steps=%.1f\n",
              axis == 0 ? 'x' : 'y', plane, static_cast<unsigned long long>(builds),
              frac(members, builds), frac(hot_members, members), frac(spanning_builds, builds),
              frac(redundant, members), static_cast<unsigned long long>(largest_spanning), frac(left, members),
              frac(conflict_epochs, builds), frac(first_conflict_steps, conflict_epochs),
              frac(epoch_steps_total, builds > 1 ? builds - 1 : 1));
  return 0;
}

/// --split-bound AXIS: the most a two-engine spatial split could gain here. Splits the free particles by the
/// plane through the first fixed particle normal to AXIS into two setups (each with every fixed particle),
/// then times, R rounds in a row: the whole case on this thread; both halves at once, one std::thread each
/// (no synchronisation, no duplicated components, no redone epochs, cross-half contacts ignored: everything a
/// real split adds is left out); each half alone. Engines are constructed before the clock starts.
int split_bound(const BuiltCase& bc, std::uint64_t steps, int axis, int repeat) {
  SimulationSetup half[2] = {bc.setup, bc.setup};
  half[0].particles.clear();
  half[1].particles.clear();
  double plane = 0.0;
  bool have_plane = false;
  for (const auto& q : bc.setup.particles)
    if (q.fixed && !have_plane) { plane = axis == 0 ? q.position_m.x : q.position_m.y; have_plane = true; }
  for (const auto& q : bc.setup.particles) {
    if (q.fixed) { half[0].particles.push_back(q); half[1].particles.push_back(q); continue; }
    half[(axis == 0 ? q.position_m.x : q.position_m.y) < plane ? 0 : 1].particles.push_back(q);
  }
  for (SimulationSetup& h : half) h.threads = 1;
  SimulationSetup whole = bc.setup;
  whole.threads = 1;
  const auto timed = [&](auto&& body) {
    const auto t0 = std::chrono::steady_clock::now();
    body();
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  const auto run_steps = [steps](fast::FastSimulation& sim) { for (std::uint64_t k = 0; k < steps; ++k) sim.step(); };
  std::printf("split_axis=%c particles=%zu halves=%zu/%zu steps=%llu\n", axis == 0 ? 'x' : 'y',
              bc.setup.particles.size(), half[0].particles.size(), half[1].particles.size(),
              static_cast<unsigned long long>(steps));
  for (int r = 1; r <= repeat; ++r) {
    fast::FastSimulation one(whole);
    const double t_whole = timed([&] { run_steps(one); });
    fast::FastSimulation a(half[0]), b(half[1]);
    const double t_both = timed([&] {
      std::thread other([&] { run_steps(b); });
      run_steps(a);
      other.join();
    });
    fast::FastSimulation a_alone(half[0]), b_alone(half[1]);
    const double t_a = timed([&] { run_steps(a_alone); });
    const double t_b = timed([&] { run_steps(b_alone); });
    std::printf("round=%d whole_s=%.3f halves_together_s=%.3f half_a_alone_s=%.3f half_b_alone_s=%.3f "
                "ceiling=%.2fx balance_ceiling=%.2fx epochs_whole/a/b=%llu/%llu/%llu active_steps_whole/a/b=%llu/%llu/%llu\n",
                r, t_whole, t_both, t_a, t_b, t_whole / t_both, t_whole / std::max(t_a, t_b),
                static_cast<unsigned long long>(one.stats().epochs), static_cast<unsigned long long>(a.stats().epochs),
                static_cast<unsigned long long>(b.stats().epochs), static_cast<unsigned long long>(one.stats().active_steps),
                static_cast<unsigned long long>(a.stats().active_steps), static_cast<unsigned long long>(b.stats().active_steps));
  }
  return 0;
}

}  // namespace

int bench_main(int argc, char** argv) {
  if (argc < 2 || std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h") {
    std::fprintf(argc < 2 ? stderr : stdout,
                 "usage: %s CASE.toml [--steps N] [--engine fast|reference] [--threads T]\n", argv[0]);
    return argc < 2 ? 2 : 0;
  }
  std::string engine = "fast";
  std::uint64_t steps = 0;
  int threads = 1;
  std::string deck_dir;
  double fraction = 0.0;
  std::uint64_t report_every = 0;
  std::uint64_t cv_every = 0;
  int split_axis = -1;
  int bound_axis = -1;
  int repeat = 1;
  for (int a = 2; a + 1 < argc; a += 2) {
    const std::string k = argv[a], v = argv[a + 1];
    if (k == "--steps") steps = std::strtoull(v.c_str(), nullptr, 10);
    else if (k == "--engine") engine = v;
    else if (k == "--threads") threads = std::atoi(v.c_str());
    else if (k == "--liggghts-deck") deck_dir = v;
    else if (k == "--fraction") fraction = std::strtod(v.c_str(), nullptr);
    else if (k == "--report-every") report_every = std::strtoull(v.c_str(), nullptr, 10);
    else if (k == "--liggghts-cv") cv_every = std::strtoull(v.c_str(), nullptr, 10);
    else if (k == "--split-report" && (v == "x" || v == "y")) split_axis = v == "x" ? 0 : 1;
    else if (k == "--split-bound" && (v == "x" || v == "y")) bound_axis = v == "x" ? 0 : 1;
    else if (k == "--repeat") repeat = std::max(1, std::atoi(v.c_str()));
    else { std::fprintf(stderr, "unknown option %s\n", k.c_str()); return 2; }
  }
  const CaseSpec spec = load_case(argv[1]);
  const BuiltCase bc = build_case(spec, threads);
  if (steps == 0 && fraction > 0.0)
    steps = static_cast<std::uint64_t>(std::llround(fraction * static_cast<double>(bc.steps)));
  if (steps == 0) steps = bc.steps;
  if (!deck_dir.empty()) return write_liggghts_deck(bc, spec, steps, deck_dir, cv_every);
  if (split_axis >= 0) return split_report(bc, steps, split_axis);
  if (bound_axis >= 0) return split_bound(bc, steps, bound_axis, repeat);
  if (engine == "fast") return run<fast::FastSimulation>(bc, steps, "fast", report_every);
  if (engine == "reference") return run<Simulation>(bc, steps, "reference", report_every);
  std::fprintf(stderr, "--engine must be fast or reference\n");
  return 2;
}

int main(int argc, char** argv) {
  // A bad case file or option value ends with the message (file, key, allowed range), not std::terminate.
  try {
    return bench_main(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_dem_fast_case: error: %s\n", e.what());
    return 2;
  }
}

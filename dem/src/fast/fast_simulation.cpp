#include "dem/fast/fast_simulation.hpp"

#include "active_kernels.hpp"
#include "build_ahead.hpp"
#include "build_kernels.hpp"
#include "cruiser_grid_view.hpp"
#include "dense_grid.hpp"
#include "free_flight_catch_up.hpp"
#include "later_sampler.hpp"
#include "small_grid.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <numbers>
#include <string>
#include <tuple>
#include <unordered_map>

#include "dem/contact/contact_model.hpp"
#include "dem/contact/effective.hpp"
#include "dem/contact/history.hpp"
#include "dem/detail/particle_setup.hpp"
#include "dem/detail/validate.hpp"
#include "dem/particles.hpp"
#include "ssdrag/error.hpp"

namespace ssdrag::dem::fast {

namespace {

using Model = contact::HertzMindlin;
using contact::pair_key;

/// Skin of the epoch pair list as a fraction of the smallest diameter (a cost trade-off only: a larger skin
/// lists more pairs, a smaller one rebuilds more often; the contact set never depends on it).
constexpr double kSkinPerMinDiameter = 0.125;
/// Every particle has a half-skin h_i: a pair is listed when its gap is below h_i + h_j, and a particle may
/// move h_i - margin in the co-moving frame before the epoch ends (an unlisted pair cannot close its gap).
/// Cruisers have skin/2. A non-cruiser moving with speed u relative to v0 gets h = u dt kEpochTargetSteps
/// (within [skin/2, kMaxHalfSkinInSkins skin]), so a fast one does not end the epoch after skin/2 / u; a
/// fixed particle (speed |v0| in the co-moving frame) gets kFixedHalfSkinInSkins skins.
constexpr double kEpochTargetSteps = 500.0;
/// Listed pairs whose two particles fly free (touch nothing now) and, at constant velocities, stay further
/// apart than 2 d + M over the longest epoch are "cold": not evaluated, and a particle with only cold pairs
/// stays lazy. A particle's deviation from its constant-velocity path at the build is checked against d
/// (kDeviationInSkins skins): beyond it, its cold pairs are made hot (re-heat). M (kColdMarginInSkins skins)
/// covers the growth of a deviation within one step (a faster drift ends the epoch).
/// Both are small (0.12 um and 0.49 um at d = 0.5 mm; until session 11 both were 1.95 um): a particle in free
/// flight does not deviate at all, only a hit one does, and then by more than any such d within a few steps,
/// so a small d costs some more re-heats (+27-38 %, partial builds of a few pairs), while 2 d + M decides how
/// many close but non-touching neighbours -- most listed pairs of a scattered cloud -- are hot: active
/// particle-steps -51 % (d_b = 5 d_s), -48 % (15 d_s), -41 % (dense d_b = 15 d_s, fraction 0.25) against the
/// old values (with waking pairs in both).
/// A smaller M (growth M/4 per step: ~0.5 m/s relative now) makes "too fast" end epochs: M/4 of this one gave
/// +10 % to +35 % builds.
constexpr double kDeviationInSkins = 1.0 / 512.0;
constexpr double kColdMarginInSkins = 1.0 / 128.0;
constexpr double kMaxHalfSkinInSkins = 2.0;
constexpr double kFixedHalfSkinInSkins = 3.5;
/// Rounding margin (see the header) as a fraction of the smallest diameter: 1 nm for d = 0.5 mm.
constexpr double kMarginPerMinDiameter = 2.0e-6;
/// Longest epoch [steps].
constexpr std::uint64_t kMaxEpochSteps = 1000;
/// A lazy particle that will leave the bounds is made active this many steps before its exit estimate
/// (exit_step: itself two steps early), so that the step's bounds check removes it as the reference does.
constexpr std::uint64_t kExitLeadSteps = 2;
/// A listed pair that can only come within the cold distance later in the epoch (its particles approach at
/// constant velocities) stays cold until this many steps before the first step it could: then it is made hot.
constexpr std::uint64_t kWakeLeadSteps = 2;
constexpr std::uint32_t kNone = 0xffffffffu;
constexpr std::uint64_t kNever = std::numeric_limits<std::uint64_t>::max();
/// Deflected cruisers are handled by a partial build (promote) instead of a full one.
constexpr bool kPromote = true;
/// Candidates of a sample caught up, tested and copied per chunk: its arrays are still in cache for the test
/// and the copy, and the catch-up's 64-lane blocks mostly full (256: 2-4 % slower samples for paper_db10).
constexpr std::size_t kNearChunk = 1024;

using detail::sphere_mass;

double skin_for(const SimulationSetup& s) {
  double d_min = 0.0;
  for (const auto& p : s.particles) d_min = (d_min == 0.0) ? p.diameter_m : std::min(d_min, p.diameter_m);
  return d_min > 0.0 ? d_min : 1.0;
}

bool equal(const Vec3& a, const Vec3& b) { return a.x == b.x && a.y == b.y && a.z == b.z; }

template <class A>
void gather(const A& src, A& dst, const std::vector<std::uint32_t>& idx) {
  dst.resize(idx.size());
  for (std::size_t k = 0; k < idx.size(); ++k) dst[k] = src[idx[k]];
}

/// Sorts pair keys (contact::pair_key of indices below n) ascending: an LSD radix sort of 11-bit digits over
/// the bits the two halves can hold (keys are integers, so the order is std::sort's).
void sort_pair_keys(std::vector<std::uint64_t>& keys, std::vector<std::uint64_t>& tmp, std::size_t n) {
  if (keys.size() < 256) {
    std::sort(keys.begin(), keys.end());
    return;
  }
  constexpr int kDigit = 11;
  constexpr std::size_t kBuckets = std::size_t{1} << kDigit;
  const int half_bits = std::max(1, static_cast<int>(std::bit_width(n)));
  tmp.resize(keys.size());
  std::uint32_t count[kBuckets];
  for (const int base : {0, 32}) {
    for (int shift = base; shift < base + half_bits; shift += kDigit) {
      std::fill(count, count + kBuckets, 0u);
      for (const std::uint64_t k : keys) ++count[(k >> shift) & (kBuckets - 1)];
      std::uint32_t sum = 0;
      for (std::uint32_t& c : count) { const std::uint32_t v = c; c = sum; sum += v; }
      for (const std::uint64_t k : keys) tmp[count[(k >> shift) & (kBuckets - 1)]++] = k;
      keys.swap(tmp);
    }
  }
}

}  // namespace

struct FastSimulation::Impl {
  SimulationSetup setup;
  std::size_t n_materials = 0;
  std::vector<contact::PairParameters> pair_table;
  double dt = 0.0, skin = 0.0, margin = 0.0;
  std::vector<double> half_skin;  ///< h_i of non-cruisers, set at each build (cruisers: skin/2)
  /// Positions at the build step of the non-cruisers and pair members: exact for active particles, the
  /// free-flight extrapolation x + v dt n for lazy ones (off by ~n ulp, far below every margin, so the
  /// lazy ones need no exact catch-up to be searched and classified).
  std::vector<double> sx, sy, sz;
  bool lazy_ok = true;  ///< false with a body force: nothing is in free flight
  Vec3 v0{};            ///< the cruisers' common velocity

  // All particles in setup (resume: state) order; never compacted. Entries of active particles are stale
  // between epoch builds (the active copy `act` is authoritative).
  Particles p;
  std::vector<std::uint8_t> alive, cruiser, forced;
  std::vector<std::uint64_t> tp;     ///< step at which p's position of a lazy particle is valid
  std::vector<std::uint32_t> slot;   ///< index in act, or kNone
  std::vector<std::uint32_t> fixed_index;
  std::vector<std::uint32_t> nc;     ///< non-cruisers (may hold removed ones until the next build)

  // Co-moving grid of the cruisers.
  double qlo[3] = {0, 0, 0};
  double h = 1.0, inv_h = 1.0;  ///< cell size [m] and its inverse
  std::int64_t gdim[3] = {1, 1, 1};
  std::vector<std::uint32_t> cell_start, cell_items;  ///< cruisers by cell (CSR)
  std::vector<double> qx, qy, qz;                     ///< co-moving positions at the grid build, by setup index
  // The same in cell order (what the neighbour queries read: contiguous), and whether the entry is still a
  // live cruiser; cell_pos: a cruiser's entry.
  std::vector<double> cq_x, cq_y, cq_z, cq_r;
  std::vector<std::uint8_t> cq_live;
  /// Per cell: live entries (cell_live_n) and a bit for "any" (cell_live_bits), which lets the queries skip
  /// rows of dropped cruisers only (CruiserGridView::for_near); cq_cell: an entry's cell.
  std::vector<std::uint32_t> cq_cell, cell_live_n;
  std::vector<std::uint64_t> cell_live_bits;
  std::vector<std::uint32_t> cell_pos;
  std::uint64_t grid_step = 0;
  double grid_L = 0.0;
  double r_cruiser_max = 0.0;
  double bounds_lo[3] = {0, 0, 0}, bounds_hi[3] = {0, 0, 0};  ///< setup.bounds as arrays (exit estimates)
  std::vector<std::uint32_t> exit_order;  ///< the cruisers of the last regrid by exit estimate (exit_est)
  std::vector<std::uint64_t> exit_est;
  std::size_t exit_cursor = 0;
  /// Lazy non-cruisers that leave the bounds within the next epoch: (activation step, particle), ascending,
  /// from the last build; activate_exiting() makes them active at that step.
  std::vector<std::pair<std::uint64_t, std::uint32_t>> exit_queue;
  std::size_t exit_queue_cursor = 0;
  std::uint64_t next_activation = kNever;  ///< the earliest step of either queue

  // Active particles of the epoch.
  Particles act;
  std::vector<std::uint32_t> act_idx;
  std::vector<double> refx, refy, refz;
  std::uint64_t epoch_step = 0, deadline = 0;

  // Pair list (keys of setup indices, i < j; local indices into act).
  std::vector<std::uint64_t> keys;
  std::vector<std::uint32_t> pa, pb;
  std::vector<double> contact2;  ///< per pair: (R_a + R_b)^2, the touching test's bound [m^2]
  std::vector<Vec3> spring;
  /// The pairs that touched at the last force evaluation (ascending), kept valid through merges, removals and
  /// installs: only they can hold a nonzero spring, so only they need the apart rule's zeroing (a loop over
  /// every listed pair was ~3 % of a paper case, ~4.5 % of a dense one). sprung_all: check every pair once
  /// (before the first evaluation and after a resume).
  std::vector<std::uint32_t> sprung;
  bool sprung_all = true;
  std::vector<std::uint8_t> touch;
  std::vector<double> pfx, pfy, pfz, tix, tiy, tiz, tjx, tjy, tjz;
  std::vector<std::uint32_t> touching;       ///< listed pairs that touch now, ascending
  std::vector<double> act_free, act_cruiser;  ///< per active particle: 1 free / 1 cruiser at the last build
  std::vector<double> act_allow2;             ///< per active particle: (h - margin)^2
  std::vector<double> rvx, rvy, rvz;          ///< per active particle: velocity of its reference path
  std::vector<double> act_dev2;               ///< per active particle: d^2 if it has cold pairs, else +inf
  bool kick_pending = false;                  ///< the last step's second half kick is not yet applied (advance)
  std::vector<std::uint8_t> dev_block;        ///< the step's kick_drift_check: a deviation in this block
  std::vector<std::uint8_t> out_block;        ///< the step's kick_drift_check: a particle outside in this block
  std::vector<std::uint8_t> defl_block;       ///< the step's kick_drift_check: a deflected cruiser in this block
  std::size_t dev_block_n = 0;                ///< active particles when the block flags were written
  // Cold pairs of the epoch (keys ascending), whether re-heated, and each particle's cold pairs (CSR over
  // the particles that have any; cold_slot: setup index -> row).
  std::vector<std::uint64_t> cold;
  std::vector<std::uint8_t> cold_done;
  /// Cold pairs made hot at a given step (the "waking" ones, see kWakeLeadSteps): (step, index in cold),
  /// ascending, from the last build; wake_pairs() heats them.
  std::vector<std::pair<std::uint64_t, std::uint32_t>> wake_queue;
  std::size_t wake_cursor = 0;
  std::uint64_t next_wake = kNever;
  std::vector<std::uint32_t> cold_slot, cold_off, cold_list, cold_members;
  std::vector<std::uint8_t> touching_now;
  std::vector<std::uint32_t> members;
  std::vector<std::uint32_t> act_contacts;
  std::vector<std::uint32_t> fixed_contacts;

  std::uint64_t step = 0;
  std::uint64_t removed = 0;
  Vec3 removed_momentum{};
  std::uint64_t builds = 0;
  FastStats st;

  // Scratch.
  std::vector<std::uint32_t> scratch, new_act, new_forced;
  std::size_t n_alive = 0;
  std::vector<std::uint8_t> mark;
  std::vector<std::uint64_t> new_keys;
  std::vector<std::uint64_t> sort_tmp;  ///< sort_pair_keys' scratch
  std::vector<Vec3> new_spring;
  std::vector<std::uint32_t> scratch2;
  double h_small_max = 0.0;  ///< largest h among the free non-cruisers at the build
  std::size_t nc_sorted = 0;  ///< nc[0, nc_sorted) is sorted (as left by the last build)
  SmallGrid nc_grid;          ///< the small non-cruisers of the last build, kept for re-references
  std::vector<std::uint32_t> large_nc;  ///< the other non-cruisers of the last build (large or fixed)
  std::vector<std::uint32_t> far_slots;
  std::vector<std::uint8_t> hit;        ///< rereference: per active particle, moved far / within reach
  // The build's non-cruisers' data in nc order, packed once per build (pack_non_cruisers): the build's passes
  // over them read these contiguously instead of gathering by index, and the batched kernels
  // (build_kernels.hpp) vectorise over them.
  std::vector<double> nc_x, nc_y, nc_z, nc_vx, nc_vy, nc_vz, nc_u, nc_r, nc_h;
  std::vector<std::uint8_t> nc_fixed;
  std::vector<double> bq_x, bq_y, bq_z, bq_vx, bq_vy, bq_vz, bq_cut, bq_t;  ///< batched queries / exits (scratch)
  std::vector<std::int32_t> bq_c0, bq_c1;
  std::vector<std::uint8_t> bq_meets;
  std::vector<std::uint32_t> bq_k;  ///< per batched entry: its index in nc
  std::vector<double> act_h;            ///< rereference: per active particle, half-skin
  std::vector<std::uint64_t> near_bits;  ///< candidates of near_candidates by setup index (bit set)
  std::vector<std::uint64_t> cruiser_bits;  ///< cruiser[i] as a bit per particle (what export_near_later copies)
  std::shared_ptr<LaterSampler> sampler;    ///< made by the first export_near_later; used on the sampling thread
  std::vector<std::uint64_t> handed_tp;      ///< the tp of a lazy particle's last state handed to the sampler
  std::vector<std::uint32_t> deflected, gone, newcomers;
  std::vector<std::uint64_t> add_keys;
  std::vector<std::size_t> insert_at;  ///< merge_keys: where each added key goes among the listed ones
  std::size_t n_inert = 0;  ///< removed particles still holding an active slot (until the next build)
  // The lazy half of the next build, found ahead on a second thread (threads >= 2; build_ahead.hpp).
  std::vector<std::uint8_t> settled;               ///< by particle: lazy since the hand-over, pairs found ahead
  std::vector<BuildAhead::Lazy> ahead_buffer;      ///< the hand-over's copies (swapped with the helper's)
  std::uint64_t ahead_regrids = 0;                 ///< st.regrids at the hand-over (a regrid voids it)
  std::unique_ptr<BuildAhead> ahead;               ///< last: its thread stops before what it reads goes away

  /// The setup without its particle list (kept in `p` instead: no second copy of 100 B per particle).
  static SimulationSetup without_particles(const SimulationSetup& s) {
    SimulationSetup c;
    c.materials = s.materials;
    c.pair_contact = s.pair_contact;
    c.time_step_s = s.time_step_s;
    c.body_acceleration_m_s2 = s.body_acceleration_m_s2;
    c.bounds = s.bounds;
    c.threads = s.threads;
    return c;
  }

  explicit Impl(const SimulationSetup& s) : setup(without_particles(s)) {
    detail::validate_setup(s);
    n_materials = s.materials.size();
    pair_table = contact::make_pair_table(s.materials, s.pair_contact);
    dt = s.time_step_s;
    bounds_lo[0] = s.bounds.lo.x; bounds_lo[1] = s.bounds.lo.y; bounds_lo[2] = s.bounds.lo.z;
    bounds_hi[0] = s.bounds.hi.x; bounds_hi[1] = s.bounds.hi.y; bounds_hi[2] = s.bounds.hi.z;
    const double d_min = skin_for(s);
    skin = kSkinPerMinDiameter * d_min;
    margin = kMarginPerMinDiameter * d_min;
    lazy_ok = equal(s.body_acceleration_m_s2, Vec3{});
  }

  void init_flags(std::size_t n) {
    alive.assign(n, 1);
    n_alive = n;
    cruiser.assign(n, 0);
    forced.assign(n, 0);
    tp.assign(n, step);
    slot.assign(n, kNone);
    exit_est.assign(n, 0);
    qx.assign(n, 0.0); qy.assign(n, 0.0); qz.assign(n, 0.0);
    cell_pos.assign(n, kNone);
    half_skin.assign(n, 0.5 * skin);
    sx.assign(n, 0.0); sy.assign(n, 0.0); sz.assign(n, 0.0);
    cold_slot.assign(n, kNone);
    touching_now.assign(n, 0);
    if (!lazy_ok) std::fill(forced.begin(), forced.end(), std::uint8_t{1});
  }

  /// v0: the most common velocity among free particles at rest-free force (ties: the smallest in
  /// lexicographic order, deterministic).
  void choose_v0() {
    v0 = Vec3{};
    if (!lazy_ok) return;
    std::map<std::tuple<double, double, double>, std::size_t> count;
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (p.fixed[i] != 0 || p.fx[i] != 0.0 || p.fy[i] != 0.0 || p.fz[i] != 0.0) continue;
      ++count[{p.vx[i] + 0.0, p.vy[i] + 0.0, p.vz[i] + 0.0}];
    }
    std::size_t best = 0;
    for (const auto& [v, c] : count) {
      if (c > best) { best = c; v0 = {std::get<0>(v), std::get<1>(v), std::get<2>(v)}; }
    }
  }

  // ---------------------------------------------------------------- lazy advance (catch-up)

  /// sx, sy, sz of the listed particles at step s (after scatter_active: active ones are in p at step s).
  void set_build_positions(const std::vector<std::uint32_t>& list, std::uint64_t s) {
    for (const std::uint32_t i : list) {
      const double t = dt * static_cast<double>(s - tp[i]);
      sx[i] = p.x[i] + p.vx[i] * t; sy[i] = p.y[i] + p.vy[i] * t; sz[i] = p.z[i] + p.vz[i] * t;
    }
  }

  /// Catches up every lazy particle in `list` (active ones are skipped) to step s.
  void catch_up(const std::vector<std::uint32_t>& list, std::uint64_t s) {
    scratch.clear();
    for (const std::uint32_t i : list) {
      if (alive[i] != 0 && slot[i] == kNone && tp[i] < s) scratch.push_back(i);
    }
    st.caught_up_steps += advance_free_flight(free_flight(), scratch, s, dt);
  }

  /// The lazy state of every particle (setup index), for the catch-up.
  [[nodiscard]] FreeFlightArrays free_flight() {
    return {p.x.data(), p.y.data(), p.z.data(), p.vx.data(), p.vy.data(), p.vz.data(),
            p.wx.data(), p.wy.data(), p.wz.data(), tp.data()};
  }

  // ---------------------------------------------------------------- co-moving grid

  [[nodiscard]] double rounding_bound(std::uint64_t s) const {
    const auto k = static_cast<double>(s - grid_step);
    const double L = grid_L + norm(v0) * dt * k;
    return k * std::ldexp(L, -52) * std::sqrt(3.0);
  }

  /// A co-moving coordinate's cell along axis a, as the queries find it (CruiserGridView::cell).
  std::int64_t cell_of(double q, int a) const {
    return cell_clamped(q, qlo[a], inv_h, gdim[a]);
  }

  /// The co-moving grid as the builds read it (`live`: dropped cruisers skipped).
  [[nodiscard]] CruiserGridView cruiser_view() const {
    CruiserGridView g;
    g.start = cell_start.data();
    g.items = cell_items.data();
    g.x = cq_x.data(); g.y = cq_y.data(); g.z = cq_z.data(); g.r = cq_r.data();
    g.live = cq_live.data();
    g.live_cells = cell_live_bits.data();
    for (int a = 0; a < 3; ++a) { g.lo[a] = qlo[a]; g.dim[a] = gdim[a]; }
    g.cell_m = h;
    g.inv_cell_m = inv_h;
    g.empty = cell_items.empty();
    return g;
  }

  template <class F>
  void for_cruisers_near(double x, double y, double z, double cut, F&& f) const {
    cruiser_view().for_near(x, y, z, cut, f);
  }

  /// Cruiser i stops being one (deflected, too close to another, or removed).
  void drop_cruiser(std::uint32_t i) {
    cruiser_bits[i >> 6] &= ~(std::uint64_t{1} << (i & 63));
    if (cruiser[i] != 0 && cell_pos[i] != kNone && cq_live[cell_pos[i]] != 0) {
      const std::uint32_t e = cell_pos[i];
      cq_live[e] = 0;
      const std::uint32_t c = cq_cell[e];
      if (--cell_live_n[c] == 0) cell_live_bits[c >> 6] &= ~(std::uint64_t{1} << (c & 63));
    }
    cruiser[i] = 0;
  }

  /// Bins the cruisers (all at step s) in the frame moving with v0; cruiser pairs closer than `margin` and
  /// cruisers with a force become non-cruisers; exit estimates are sorted.
  void regrid(std::uint64_t s) {
    ++st.regrids;
    std::vector<std::uint32_t> cr;
    for (std::uint32_t i = 0; i < p.size(); ++i) {
      if (cruiser[i] != 0 && alive[i] != 0) cr.push_back(i);
    }
    catch_up(cr, s);
    const Vec3 shift = v0 * (dt * static_cast<double>(s));
    double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
    r_cruiser_max = 0.0;
    grid_L = 0.0;
    for (const std::uint32_t i : cr) {
      const std::uint32_t k = slot[i];
      const double x = k == kNone ? p.x[i] : act.x[k], y = k == kNone ? p.y[i] : act.y[k],
                   z = k == kNone ? p.z[i] : act.z[k];
      qx[i] = x - shift.x; qy[i] = y - shift.y; qz[i] = z - shift.z;
      lo[0] = std::min(lo[0], qx[i]); hi[0] = std::max(hi[0], qx[i]);
      lo[1] = std::min(lo[1], qy[i]); hi[1] = std::max(hi[1], qy[i]);
      lo[2] = std::min(lo[2], qz[i]); hi[2] = std::max(hi[2], qz[i]);
      r_cruiser_max = std::max(r_cruiser_max, p.radius_m[i]);
      grid_L = std::max({grid_L, std::abs(x), std::abs(y), std::abs(z)});
    }
    grid_step = s;
    cell_items.clear();
    cell_pos.assign(p.size(), kNone);
    cell_start.assign(2, 0);
    gdim[0] = gdim[1] = gdim[2] = 1;
    exit_order.clear();
    exit_cursor = 0;
    cell_live_n.assign(1, 0);
    cell_live_bits.assign(1, 0);
    if (cr.empty()) return;
    h = 2.0 * r_cruiser_max + skin + 2.0 * margin;
    auto dims = [&]() {
      double count = 1.0;
      for (int a = 0; a < 3; ++a) count *= std::floor((hi[a] - lo[a]) / h) + 1.0;
      return count;
    };
    while (dims() > 8.0 * static_cast<double>(cr.size()) + 1024.0) h *= 1.5;
    inv_h = 1.0 / h;
    for (int a = 0; a < 3; ++a) {
      qlo[a] = lo[a];
      gdim[a] = static_cast<std::int64_t>(std::floor((hi[a] - lo[a]) / h)) + 1;
    }
    const auto ncell = static_cast<std::size_t>(gdim[0] * gdim[1] * gdim[2]);
    cell_start.assign(ncell + 1, 0);
    auto cell_index = [&](std::uint32_t i) {
      const std::int64_t cx = std::min(gdim[0] - 1, cell_of(qx[i], 0));
      const std::int64_t cy = std::min(gdim[1] - 1, cell_of(qy[i], 1));
      const std::int64_t cz = std::min(gdim[2] - 1, cell_of(qz[i], 2));
      return static_cast<std::size_t>((cz * gdim[1] + cy) * gdim[0] + cx);
    };
    for (const std::uint32_t i : cr) ++cell_start[cell_index(i) + 1];
    for (std::size_t c = 0; c < ncell; ++c) cell_start[c + 1] += cell_start[c];
    cell_items.resize(cr.size());
    {
      std::vector<std::uint32_t> cursor(cell_start.begin(), cell_start.end() - 1);
      for (const std::uint32_t i : cr) cell_items[cursor[cell_index(i)]++] = i;
    }
    cq_x.resize(cr.size()); cq_y.resize(cr.size()); cq_z.resize(cr.size()); cq_r.resize(cr.size());
    cq_live.assign(cr.size(), 1);
    cq_cell.resize(cr.size());
    cell_live_n.assign(ncell, 0);
    cell_live_bits.assign((ncell + 63) / 64, 0);
    for (std::size_t c = 0; c < ncell; ++c) {
      for (std::uint32_t e = cell_start[c]; e < cell_start[c + 1]; ++e) cq_cell[e] = static_cast<std::uint32_t>(c);
      cell_live_n[c] = cell_start[c + 1] - cell_start[c];
      if (cell_live_n[c] != 0) cell_live_bits[c >> 6] |= std::uint64_t{1} << (c & 63);
    }
    for (std::size_t e = 0; e < cr.size(); ++e) {
      const std::uint32_t i = cell_items[e];
      cell_pos[i] = static_cast<std::uint32_t>(e);
      cq_x[e] = qx[i]; cq_y[e] = qy[i]; cq_z[e] = qz[i]; cq_r[e] = p.radius_m[i];
    }
    // Near cruiser pairs (and overlapping ones) are made non-cruisers.
    mark.assign(p.size(), 0);
    for (const std::uint32_t i : cr) {
      const double cut = p.radius_m[i] + r_cruiser_max + margin;
      for_cruisers_near(qx[i], qy[i], qz[i], cut, [&](std::uint32_t j, double jx, double jy, double jz, double rj) {
        if (j <= i) return;
        const double dx = qx[i] - jx, dy = qy[i] - jy, dz = qz[i] - jz;
        const double c2 = p.radius_m[i] + rj + margin;
        if (dx * dx + dy * dy + dz * dz < c2 * c2) { mark[i] = 1; mark[j] = 1; }
      });
    }
    for (const std::uint32_t i : cr) {
      if (mark[i] != 0) { drop_cruiser(i); nc.push_back(i); }
    }
    // Exit estimates (steps from s until the centre could leave the bounds), sorted.
    for (const std::uint32_t i : cr) {
      if (cruiser[i] == 0) continue;
      exit_est[i] = exit_step(i, s);
      exit_order.push_back(i);
    }
    std::sort(exit_order.begin(), exit_order.end(), [&](std::uint32_t a, std::uint32_t b) {
      return exit_est[a] != exit_est[b] ? exit_est[a] < exit_est[b] : a < b;
    });
  }

  /// Conservative: the first step at or after which particle i (position at step s in p or act, constant
  /// velocity) could be outside the bounds, minus a safety of 2 steps.
  [[nodiscard]] std::uint64_t exit_step(std::uint32_t i, std::uint64_t s) const {
    const std::uint32_t k = slot[i];
    const double tl = k == kNone ? dt * static_cast<double>(s - tp[i]) : 0.0;  // lazy: free flight since tp
    const double x[3] = {k == kNone ? p.x[i] + p.vx[i] * tl : act.x[k], k == kNone ? p.y[i] + p.vy[i] * tl : act.y[k],
                         k == kNone ? p.z[i] + p.vz[i] * tl : act.z[k]};
    const double v[3] = {k == kNone ? p.vx[i] : act.vx[k], k == kNone ? p.vy[i] : act.vy[k],
                         k == kNone ? p.vz[i] : act.vz[k]};
    return exit_step_from(x, v, s, bounds_lo, bounds_hi, dt);
  }

  // ---------------------------------------------------------------- epoch build

  void scatter_active() {
    for (std::size_t k = 0; k < act_idx.size(); ++k) {
      const std::uint32_t i = act_idx[k];
      p.x[i] = act.x[k]; p.y[i] = act.y[k]; p.z[i] = act.z[k];
      p.vx[i] = act.vx[k]; p.vy[i] = act.vy[k]; p.vz[i] = act.vz[k];
      p.wx[i] = act.wx[k]; p.wy[i] = act.wy[k]; p.wz[i] = act.wz[k];
      p.fx[i] = act.fx[k]; p.fy[i] = act.fy[k]; p.fz[i] = act.fz[k];
      p.tx[i] = act.tx[k]; p.ty[i] = act.ty[k]; p.tz[i] = act.tz[k];
      tp[i] = step_at_build;
    }
  }
  std::uint64_t step_at_build = 0;

  void add_pair(std::uint32_t a, std::uint32_t b) {
    if (p.fixed[a] != 0 && p.fixed[b] != 0) return;  // neither can move (reference: not listed)
    new_keys.push_back(a < b ? pair_key(a, b) : pair_key(b, a));
  }

  /// sx, sy, sz of the non-cruisers at step s (set_build_positions' expressions), and their positions,
  /// velocities and co-moving speeds |v - v0| packed in nc order.
  void pack_non_cruisers(std::uint64_t s) {
    const std::size_t n = nc.size();
    nc_x.resize(n); nc_y.resize(n); nc_z.resize(n); nc_vx.resize(n); nc_vy.resize(n); nc_vz.resize(n);
    nc_u.resize(n); nc_r.resize(n); nc_h.resize(n); nc_fixed.resize(n);
    for (std::size_t k = 0; k < n; ++k) {
      const std::uint32_t i = nc[k];
      nc_r[k] = p.radius_m[i];
      nc_fixed[k] = p.fixed[i];
      const double t = dt * static_cast<double>(s - tp[i]);
      const double vx = p.vx[i], vy = p.vy[i], vz = p.vz[i];
      const double x = p.x[i] + vx * t, y = p.y[i] + vy * t, z = p.z[i] + vz * t;
      sx[i] = x; sy[i] = y; sz[i] = z;
      nc_x[k] = x; nc_y[k] = y; nc_z[k] = z; nc_vx[k] = vx; nc_vy[k] = vy; nc_vz[k] = vz;
    }
    kernels::speeds_relative(n, nc_vx.data(), nc_vy.data(), nc_vz.data(), v0.x, v0.y, v0.z, nc_u.data());
  }

  /// h_i (see kEpochTargetSteps); the co-moving displacement allowed in an epoch is h_i - margin.
  [[nodiscard]] double hskin(std::uint32_t i) const { return cruiser[i] != 0 ? 0.5 * skin : half_skin[i]; }
  /// Pairs among the small free non-cruisers (radius <= 2 r_min) with a gap below h_i + h_j (positions sx,
  /// sy, sz), from the grid kept for the epoch's re-references. `found_ahead` (may be null): by particle, the
  /// lazy ones whose pairs among themselves were found ahead (build_ahead.hpp). The particles: scratch2, listed
  /// by rebuild.
  void small_nc_pairs(double r_small_max, const std::uint8_t* found_ahead) {
    nc_grid.build(scratch2, sx.data(), sy.data(), sz.data(), p.radius_m.data(), half_skin.data(), r_small_max, skin);
    nc_grid.pairs(new_keys, found_ahead, h_small_max);
  }

  /// The build's pairs of the non-cruisers (but the ones settled ahead, with use_ahead) with the cruisers:
  /// cruiser_pairs_of for each, its query's cells found for all of them at once (kernels::query_cells, branch
  /// free: one query at a time, the six cell computations and for_near's early return were ~16 % of a one-thread
  /// d_b = 15 d_s run by perf's source lines), then the cells of the queries that meet the grid read.
  void cruiser_pairs_of_non_cruisers(const CruiserGridView& grid, const Vec3& shift, bool use_ahead) {
    if (grid.empty) return;
    constexpr std::int64_t kMaxDim = std::numeric_limits<std::int32_t>::max() - 1;
    if (grid.dim[0] > kMaxDim || grid.dim[1] > kMaxDim || grid.dim[2] > kMaxDim) {
      for (const std::uint32_t a : nc) {  // beyond int32 cells: one query at a time
        if (use_ahead && settled[a] != 0) continue;
        const double q[3] = {sx[a] - shift.x, sy[a] - shift.y, sz[a] - shift.z};
        cruiser_pairs_of(grid, q, p.radius_m[a], half_skin[a], skin, margin, r_cruiser_max,
                         [&](std::uint32_t j) { add_pair(a, j); });
      }
      return;
    }
    bq_k.clear();
    for (std::size_t k = 0; k < nc.size(); ++k) {
      if (use_ahead && settled[nc[k]] != 0) continue;
      bq_k.push_back(static_cast<std::uint32_t>(k));
    }
    const std::size_t m = bq_k.size();
    bq_x.resize(m); bq_y.resize(m); bq_z.resize(m); bq_cut.resize(m);
    bq_c0.resize(3 * m); bq_c1.resize(3 * m); bq_meets.resize(m);
    for (std::size_t e = 0; e < m; ++e) {
      const std::uint32_t k = bq_k[e];
      bq_x[e] = nc_x[k] - shift.x; bq_y[e] = nc_y[k] - shift.y; bq_z[e] = nc_z[k] - shift.z;
      // cruiser_pairs_of's reach, summed as there.
      const double skin_a = nc_h[k] + 0.5 * skin;
      bq_cut[e] = nc_r[k] + r_cruiser_max + skin_a + margin;
    }
    kernels::QueryGrid g;
    for (int a = 0; a < 3; ++a) { g.lo[a] = grid.lo[a]; g.dim[a] = grid.dim[a]; }
    g.inv_cell_m = grid.inv_cell_m;
    kernels::query_cells(m, bq_x.data(), bq_y.data(), bq_z.data(), bq_cut.data(), g, bq_c0.data(), bq_c1.data(),
                         bq_meets.data());
    for (std::size_t e = 0; e < m; ++e) {
      if (bq_meets[e] == 0) continue;
      const std::uint32_t k = bq_k[e], a = nc[k];
      const std::int64_t c0[3] = {bq_c0[3 * e], bq_c0[3 * e + 1], bq_c0[3 * e + 2]};
      const std::int64_t c1[3] = {bq_c1[3 * e], bq_c1[3 * e + 1], bq_c1[3 * e + 2]};
      const double q[3] = {bq_x[e], bq_y[e], bq_z[e]};
      cruiser_pairs_in_cells(grid, c0, c1, q, nc_r[k], nc_h[k], skin, margin,
                             [&](std::uint32_t j) { add_pair(a, j); });
    }
  }

  /// Epoch build at step s (all active particles at step s). Lists every pair with a non-cruiser within
  /// R_i + R_j + skin, decides the active set, carries the springs over.
  void rebuild(std::uint64_t s) {
    add_keys.clear();  // pairs added by this step's partial builds: this build lists every pair anew
    ++builds;
    ++st.epochs;
    step_at_build = s;
    scatter_active();
    // Cruisers whose velocity changed (they touched something) become non-cruisers now, before their next
    // force evaluation.
    for (const std::uint32_t i : act_idx) {
      if (cruiser[i] != 0 && !(p.vx[i] == v0.x && p.vy[i] == v0.y && p.vz[i] == v0.z)) {
        drop_cruiser(i);
        nc.push_back(i);
      }
    }
    // The build ahead reads the co-moving grid: done before a regrid changes it. At the planned step this
    // thread takes its share of what is left of it instead of waiting idle.
    if (ahead) {
      ahead->help_and_wait(s);
      st.ahead_helped += ahead->helped();
    }
    if (!exit_order.empty() && rounding_bound(s) > 0.25 * margin) regrid(s);
    // nc was sorted at the last build; only what was appended since needs sorting.
    const auto mid_nc = nc.begin() + static_cast<std::ptrdiff_t>(std::min(nc_sorted, nc.size()));
    std::sort(mid_nc, nc.end());
    std::inplace_merge(nc.begin(), mid_nc, nc.end());
    nc.erase(std::unique(nc.begin(), nc.end()), nc.end());
    nc.erase(std::remove_if(nc.begin(), nc.end(), [&](std::uint32_t i) { return alive[i] == 0; }), nc.end());
    nc_sorted = nc.size();
    pack_non_cruisers(s);
    // A non-cruiser's h from its co-moving speed at the build (a fixed one: a constant), and h_small_max =
    // std::max of 0.5 skin and the free ones' h.
    h_small_max = kernels::half_skins(nc.size(), nc_u.data(), nc_fixed.data(), dt, kEpochTargetSteps, 0.5 * skin,
                                      kMaxHalfSkinInSkins * skin, kFixedHalfSkinInSkins * skin, 0.5 * skin,
                                      nc_h.data());
    for (std::size_t k = 0; k < nc.size(); ++k) half_skin[nc[k]] = nc_h[k];

    // Pairs among non-cruisers: a dense grid for the small ones, large ones against all.
    new_keys.clear();
    double r_min = 1e300;
    if (!nc_r.empty()) r_min = std::min(r_min, kernels::min_value(nc_r.size(), nc_r.data()));
    double r_small_max = 0.0;
    scratch.clear();  // large non-cruisers
    scratch2.clear();  // the small free ones (small_nc_pairs)
    std::vector<std::uint32_t>& large_k = bq_k;  // the large ones' places in nc
    large_k.clear();
    for (std::size_t k = 0; k < nc.size(); ++k) {
      if (nc_r[k] > 2.0 * r_min || nc_fixed[k] != 0) {
        scratch.push_back(nc[k]);
        large_k.push_back(static_cast<std::uint32_t>(k));
      } else {
        r_small_max = std::max(r_small_max, nc_r[k]);
        scratch2.push_back(nc[k]);
      }
    }
    const bool use_ahead = ahead && lazy_ok && ahead->ready_for(s, r_min) && st.regrids == ahead_regrids;
    if (use_ahead) {
      settle_lazy_found_ahead();
      ++st.builds_ahead;
    }
    small_nc_pairs(r_small_max, use_ahead ? settled.data() : nullptr);
    if (use_ahead) {
      for (const std::uint64_t key : ahead->lazy_pairs()) {
        if (settled[contact::key_first(key)] != 0 && settled[contact::key_second(key)] != 0) {
          new_keys.push_back(key);
          ++st.pairs_ahead;
        }
      }
    }
    large_nc = scratch;
    // Each large one against every other non-cruiser (a large partner only once: from the larger index).
    for (const std::uint32_t kl : large_k) {
      const std::uint32_t l = nc[kl];
      const double xl = nc_x[kl], yl = nc_y[kl], zl = nc_z[kl], rl = nc_r[kl], hl = nc_h[kl];
      for (std::size_t k = 0; k < nc.size(); ++k) {
        const double ex = xl - nc_x[k], ey = yl - nc_y[k], ez = zl - nc_z[k];
        const double cut = rl + nc_r[k] + hl + nc_h[k];
        if (ex * ex + ey * ey + ez * ez < cut * cut) {
          const std::uint32_t j = nc[k];
          if (j == l || ((nc_r[k] > 2.0 * r_min || nc_fixed[k] != 0) && j < l)) continue;
          add_pair(l, j);
        }
      }
    }
    // Non-cruisers against cruisers, in the co-moving frame (approximate cruiser positions: + margin).
    const Vec3 shift = v0 * (dt * static_cast<double>(s));
    const CruiserGridView grid = cruiser_view();
    cruiser_pairs_of_non_cruisers(grid, shift, use_ahead);
    if (use_ahead) {
      const auto& lazy = ahead->with_cruiser_lazy();
      const auto& cr = ahead->with_cruiser_cruiser();
      for (std::size_t m = 0; m < lazy.size(); ++m) {
        if (settled[lazy[m]] != 0 && cruiser[cr[m]] != 0) {  // a live grid entry
          add_pair(lazy[m], cr[m]);
          ++st.pairs_ahead;
        }
      }
    }
    sort_pair_keys(new_keys, sort_tmp, p.size());

    // Forced-active particles (active until removed): about to leave the bounds (or everything, with a body
    // force). The non-cruisers that leave within the next epoch are queued, to be made active just before.
    if (lazy_ok) {
      const std::uint64_t horizon = s + kMaxEpochSteps + 3;  // beyond it: queued at the next build
      exit_queue.clear();
      exit_queue_cursor = 0;
      auto schedule = [&](std::uint32_t i, std::uint64_t exit) {
        if (exit <= s + kExitLeadSteps) {
          forced[i] = 1;
        } else if (exit <= horizon) {
          exit_queue.emplace_back(exit - kExitLeadSteps, i);
        }
      };
      // Exit estimates of the non-cruisers (exit_step's positions and velocities), batched.
      bq_k.clear();
      for (std::size_t k = 0; k < nc.size(); ++k) {
        const std::uint32_t i = nc[k];
        if (use_ahead && settled[i] != 0) continue;
        if (p.fixed[i] == 0 && forced[i] == 0) bq_k.push_back(static_cast<std::uint32_t>(k));
      }
      const std::size_t m = bq_k.size();
      bq_x.resize(m); bq_y.resize(m); bq_z.resize(m); bq_vx.resize(m); bq_vy.resize(m); bq_vz.resize(m);
      bq_t.resize(m);
      // exit_step's state: act's for an active particle (its velocity there is p's after scatter_active),
      // else the free-flight position at s (sx's expression, as exit_step's).
      for (std::size_t e = 0; e < m; ++e) {
        const std::uint32_t k = bq_k[e], a = slot[nc[k]];
        bq_x[e] = a == kNone ? nc_x[k] : act.x[a];
        bq_y[e] = a == kNone ? nc_y[k] : act.y[a];
        bq_z[e] = a == kNone ? nc_z[k] : act.z[a];
        bq_vx[e] = a == kNone ? nc_vx[k] : act.vx[a];
        bq_vy[e] = a == kNone ? nc_vy[k] : act.vy[a];
        bq_vz[e] = a == kNone ? nc_vz[k] : act.vz[a];
      }
      kernels::exit_times(m, bq_x.data(), bq_y.data(), bq_z.data(), bq_vx.data(), bq_vy.data(), bq_vz.data(),
                          bounds_lo, bounds_hi, dt, bq_t.data());
      for (std::size_t e = 0; e < m; ++e) schedule(nc[bq_k[e]], exit_step_of_time(bq_t[e], s));
      if (use_ahead) {
        const auto& lazy = ahead->lazy();
        for (std::size_t k = 0; k < lazy.size(); ++k) {
          if (settled[lazy[k].id] != 0) schedule(lazy[k].id, ahead->exit_steps()[k]);
        }
      }
      std::sort(exit_queue.begin(), exit_queue.end());
      activate_cruisers_exiting(s, new_forced);
    }
    classify_pairs(s);
    // The new active set: forced particles and the particles of hot pairs, ascending.
    new_act.clear();
    for (const std::uint64_t key : new_keys) {
      new_act.push_back(contact::key_first(key));
      new_act.push_back(contact::key_second(key));
    }
    for (const std::uint32_t i : act_idx) {
      if (alive[i] != 0 && forced[i] != 0) new_act.push_back(i);
    }
    for (const std::uint32_t i : nc) {
      if (forced[i] != 0) new_act.push_back(i);
    }
    for (const std::uint32_t i : new_forced) new_act.push_back(i);  // forced particles stay active until removed
    new_forced.clear();
    if (!lazy_ok) {
      for (std::uint32_t i = 0; i < p.size(); ++i) if (alive[i] != 0) new_act.push_back(i);
    }
    std::sort(new_act.begin(), new_act.end());
    new_act.erase(std::unique(new_act.begin(), new_act.end()), new_act.end());
    new_act.erase(std::remove_if(new_act.begin(), new_act.end(), [&](std::uint32_t i) { return alive[i] == 0; }),
                  new_act.end());
    // Particles leaving the active set have no pair: their force at this evaluation is zero.
    for (const std::uint32_t i : act_idx) slot[i] = kNone;
    for (const std::uint32_t i : new_act) slot[i] = 0;  // marks "stays/becomes active" for the loop below
    for (const std::uint32_t i : act_idx) {
      if (alive[i] != 0 && slot[i] == kNone) {
        p.fx[i] = p.fy[i] = p.fz[i] = 0.0;
        p.tx[i] = p.ty[i] = p.tz[i] = 0.0;
      }
    }
    for (const std::uint32_t i : new_act) slot[i] = kNone;
    catch_up(new_act, s);

    install(s);
    index_cold_pairs();

    // Deadline: the epoch cap and the lazy non-cruisers' constant co-moving speeds.
    deadline = s + kMaxEpochSteps;
    // Per lazy one with u = norm(p.velocity(i) - v0) > 0 (its velocity and h are the build's, nc_u and nc_h):
    // k = floor((h_i - margin) / (u dt)), k >= 1 ? min(k, 1e15) : 1 steps.
    bq_meets.resize(nc.size());
    for (std::size_t q = 0; q < nc.size(); ++q) bq_meets[q] = slot[nc[q]] == kNone ? 1 : 0;
    const double ks = kernels::min_deadline_steps(nc.size(), nc_h.data(), nc_u.data(), bq_meets.data(), margin, dt);
    if (ks <= 1e15) deadline = std::min(deadline, s + static_cast<std::uint64_t>(ks));
    set_next_activation();
    next_wake = wake_queue.empty() ? kNever : wake_queue.front().first;
    st.non_cruisers = nc.size();
    if (use_ahead) {
      for (const BuildAhead::Lazy& q : ahead->lazy()) settled[q.id] = 0;
    }
    if (setup.threads >= 2 && lazy_ok) hand_over_next_build(r_min);
  }

  /// Cruisers of the exit order whose activation step (exit estimate - kExitLeadSteps) is at or before s become
  /// forced; the lazy ones are appended to `lazy` (to be made active at s). Forced, i.e. active until removed:
  /// the exit order is passed once per regrid, so no later build would queue them again (the non-cruisers'
  /// exits are estimated anew at every build, and their queue entries need no such flag).
  void activate_cruisers_exiting(std::uint64_t s, std::vector<std::uint32_t>& lazy) {
    while (exit_cursor < exit_order.size() && exit_est[exit_order[exit_cursor]] <= s + kExitLeadSteps) {
      const std::uint32_t i = exit_order[exit_cursor++];
      if (alive[i] == 0 || cruiser[i] == 0 || forced[i] != 0) continue;
      forced[i] = 1;
      if (slot[i] == kNone) lazy.push_back(i);
    }
  }

  void set_next_activation() {
    next_activation = kNever;
    if (exit_cursor < exit_order.size()) {
      const std::uint64_t e = exit_est[exit_order[exit_cursor]];
      next_activation = e > kExitLeadSteps ? e - kExitLeadSteps : 0;
    }
    if (exit_queue_cursor < exit_queue.size()) next_activation = std::min(next_activation, exit_queue[exit_queue_cursor].first);
  }

  /// Mid-epoch, step s: the lazy particles that will leave the bounds soon (exit_queue, and the cruisers'
  /// exit order) join the active set, a few steps before they can leave (the kernel's bounds check then
  /// removes them at the reference's step). Made active at the build instead (until session 10), they were
  /// stepped for up to an epoch before leaving: 17 % of the active particle-steps of the paper's d_b = 5 d_s
  /// case, 7 % at 15 d_s.
  void activate_exiting(std::uint64_t s) {
    newcomers.clear();
    activate_cruisers_exiting(s, newcomers);
    while (exit_queue_cursor < exit_queue.size() && exit_queue[exit_queue_cursor].first <= s) {
      const std::uint32_t i = exit_queue[exit_queue_cursor++].second;
      // Already active (through a pair, or forced): its own bounds check runs; the next build re-queues it.
      if (alive[i] != 0 && slot[i] == kNone && cruiser[i] == 0) newcomers.push_back(i);
    }
    if (!newcomers.empty()) {
      ++st.exit_activations;
      admit(s);
    }
    set_next_activation();
  }

  /// Marks the particles handed over at the last build that are still lazy as they were (same lazy step,
  /// alive, not active): their pairs among themselves and with the cruisers, and their exits, were found ahead.
  void settle_lazy_found_ahead() {
    settled.resize(p.size(), 0);
    for (const BuildAhead::Lazy& q : ahead->lazy()) {
      const std::uint32_t i = q.id;
      if (alive[i] != 0 && slot[i] == kNone && cruiser[i] == 0 && tp[i] == q.tp) settled[i] = 1;
    }
  }

  /// Hands the next build's lazy half (build_ahead.hpp) to the helper thread: the build at the deadline, the
  /// lazy non-cruisers as they are now.
  void hand_over_next_build(double r_min) {
    if (!ahead) ahead = std::make_unique<BuildAhead>(p.size());
    BuildAhead::Plan pl;
    pl.step = deadline;
    const Vec3 shift = v0 * (dt * static_cast<double>(deadline));
    pl.shift_m[0] = shift.x; pl.shift_m[1] = shift.y; pl.shift_m[2] = shift.z;
    pl.r_min_m = r_min;
    pl.skin_m = skin;
    pl.margin_m = margin;
    pl.r_cruiser_max_m = r_cruiser_max;
    pl.dt_s = dt;
    for (int a = 0; a < 3; ++a) { pl.bounds_lo[a] = bounds_lo[a]; pl.bounds_hi[a] = bounds_hi[a]; }
    ahead_buffer.clear();
    for (const std::uint32_t i : nc) {
      if (slot[i] != kNone || p.fixed[i] != 0) continue;
      ahead_buffer.push_back({i, tp[i], p.x[i], p.y[i], p.z[i], p.vx[i], p.vy[i], p.vz[i], p.radius_m[i], half_skin[i]});
    }
    ahead->start(pl, ahead_buffer, cruiser_view());
    ahead_regrids = st.regrids;
  }

  /// For a pair at separation d (i minus j) and relative velocity u at step s that comes within c at constant
  /// velocities during the epoch but is further apart now: the step at which it must be made hot, kWakeLeadSteps
  /// before the first step at which it could be within c; s if that is no later than s + kWakeLeadSteps.
  /// The step is checked as the closest approach is (the same expressions): |d + t u| > c at its time t, and t is
  /// before the closest approach, so the separation only shrinks up to t -- within [0, t] the pair is cold.
  [[nodiscard]] std::uint64_t wake_step(std::uint64_t s, double dx, double dy, double dz, double ux, double uy,
                                        double uz, double c) const {
    const double a = ux * ux + uy * uy + uz * uz, b = dx * ux + dy * uy + dz * uz;
    const double e = dx * dx + dy * dy + dz * dz - c * c;
    if (!(e > 0.0) || !(b < 0.0) || !(a > 0.0)) return s;
    const double disc = b * b - a * e;
    if (!(disc >= 0.0)) return s;
    const double t_in = e / (std::sqrt(disc) - b);  // the smaller root of a t^2 + 2 b t + e, stably
    const double k = std::floor(t_in / dt) - static_cast<double>(kWakeLeadSteps);
    if (!(k >= 1.0)) return s;
    const double t = dt * k;
    if (!(t * a <= -b)) return s;  // t after the closest approach: rounding at a grazing pass
    const double mx = dx + t * ux, my = dy + t * uy, mz = dz + t * uz;
    if (!(mx * mx + my * my + mz * mz > c * c)) return s;
    return s + static_cast<std::uint64_t>(k);
  }

  /// Mid-epoch, step s: the waking cold pairs whose step has come become hot (their lazy particles join the
  /// active set), before this step's force evaluation. Made hot at the build instead (until session 11), their
  /// particles were stepped from the build on: most of the listed pairs of a scattered cloud approach late in
  /// the epoch or beyond it.
  void wake_pairs(std::uint64_t s) {
    newcomers.clear();
    const std::size_t listed = add_keys.size();
    // A pair re-heated already (a member left its path) is skipped by heat_pair.
    while (wake_cursor < wake_queue.size() && wake_queue[wake_cursor].first <= s) {
      heat_pair(wake_queue[wake_cursor++].second);
    }
    if (add_keys.size() > listed) {
      ++st.pair_wakes;
      admit(s);
    }
    next_wake = wake_cursor < wake_queue.size() ? wake_queue[wake_cursor].first : kNever;
  }

  /// Splits the listed pairs (new_keys) into hot ones (new_keys) and cold ones (see kDeviationInSkins), from
  /// the particles' positions at step s (sx, sy, sz) and velocities. A particle touching anything now will change its
  /// velocity: all its pairs are hot.
  void classify_pairs(std::uint64_t s) {
    cold.clear();
    wake_queue.clear();
    wake_cursor = 0;
    members.clear();
    for (const std::uint64_t key : new_keys) {
      members.push_back(contact::key_first(key));
      members.push_back(contact::key_second(key));
    }
    set_build_positions(members, s);
    for (const std::uint64_t key : new_keys) {
      const std::uint32_t i = contact::key_first(key), j = contact::key_second(key);
      const double dx = sx[i] - sx[j], dy = sy[i] - sy[j], dz = sz[i] - sz[j];
      const double rs = p.radius_m[i] + p.radius_m[j];
      if (dx * dx + dy * dy + dz * dz < rs * rs) { touching_now[i] = 1; touching_now[j] = 1; }
    }
    const double horizon_s = dt * static_cast<double>(kMaxEpochSteps + 2);
    const double gap_keep = 2.0 * kDeviationInSkins * skin + kColdMarginInSkins * skin;
    std::size_t w = 0;
    for (const std::uint64_t key : new_keys) {
      const std::uint32_t i = contact::key_first(key), j = contact::key_second(key);
      bool hot = touching_now[i] != 0 || touching_now[j] != 0;
      if (!hot) {
        // Closest approach over [0, horizon] at constant velocities.
        const double dx = sx[i] - sx[j], dy = sy[i] - sy[j], dz = sz[i] - sz[j];
        const double ux = p.vx[i] - p.vx[j], uy = p.vy[i] - p.vy[j], uz = p.vz[i] - p.vz[j];
        const double uu = ux * ux + uy * uy + uz * uz;
        const double t = uu > 0.0 ? std::clamp(-(dx * ux + dy * uy + dz * uz) / uu, 0.0, horizon_s) : 0.0;
        const double mx = dx + t * ux, my = dy + t * uy, mz = dz + t * uz;
        const double c = p.radius_m[i] + p.radius_m[j] + gap_keep;
        hot = mx * mx + my * my + mz * mz <= c * c;
        if (hot) {
          const std::uint64_t wake = wake_step(s, dx, dy, dz, ux, uy, uz, c);
          if (wake > s) {
            wake_queue.emplace_back(wake, static_cast<std::uint32_t>(cold.size()));
            cold.push_back(key);
            continue;
          }
        }
      }
      if (hot) new_keys[w++] = key;
      else cold.push_back(key);
    }
    std::sort(wake_queue.begin(), wake_queue.end());
    new_keys.resize(w);
    for (const std::uint32_t i : members) touching_now[i] = 0;
  }

  /// Each particle's cold pairs (after install: slots are set), and the deviation allowances.
  void index_cold_pairs() {
    for (const std::uint32_t i : cold_members) cold_slot[i] = kNone;
    cold_members.clear();
    for (const std::uint64_t key : cold) {
      for (const std::uint32_t i : {contact::key_first(key), contact::key_second(key)}) {
        if (cold_slot[i] == kNone) { cold_slot[i] = static_cast<std::uint32_t>(cold_members.size()); cold_members.push_back(i); }
      }
    }
    const std::size_t m = cold_members.size();
    cold_off.assign(m + 1, 0);
    for (const std::uint64_t key : cold) { ++cold_off[cold_slot[contact::key_first(key)] + 1]; ++cold_off[cold_slot[contact::key_second(key)] + 1]; }
    for (std::size_t r = 0; r < m; ++r) cold_off[r + 1] += cold_off[r];
    cold_list.resize(2 * cold.size());
    scratch.assign(cold_off.begin(), cold_off.end() - 1);
    for (std::size_t q = 0; q < cold.size(); ++q) {
      cold_list[scratch[cold_slot[contact::key_first(cold[q])]]++] = static_cast<std::uint32_t>(q);
      cold_list[scratch[cold_slot[contact::key_second(cold[q])]]++] = static_cast<std::uint32_t>(q);
    }
    cold_done.assign(cold.size(), 0);
    for (std::size_t k = 0; k < act_idx.size(); ++k) act_dev2[k] = dev_allow2(act_idx[k]);
  }

  [[nodiscard]] double dev_allow2(std::uint32_t i) const {
    if (cold_slot[i] == kNone) return std::numeric_limits<double>::infinity();
    const double d = kDeviationInSkins * skin;
    return d * d;
  }

  /// f(k) for the active slots k < n in the blocks (kernels::kDeviationBlock slots each) flagged in `block` by
  /// the step's kick_drift_check (blocks without a flag hold no slot its test would pick).
  template <class F>
  void for_flagged(const std::vector<std::uint8_t>& block, std::size_t n, F&& f) const {
    for (std::size_t b0 = 0; b0 < n; b0 += kernels::kDeviationBlock) {
      if (block[b0 / kernels::kDeviationBlock] == 0) continue;
      for (std::size_t k = b0; k < std::min(n, b0 + kernels::kDeviationBlock); ++k) f(k);
    }
  }

  /// Active slot k holds a cruiser (at the last build) whose velocity is no longer v0 (kick_drift_check's test).
  [[nodiscard]] bool cruiser_deflected(std::size_t k) const {
    return act_cruiser[k] != 0.0 && !(act.vx[k] == v0.x && act.vy[k] == v0.y && act.vz[k] == v0.z);
  }

  /// Active particles that left their reference path by more than d: their cold pairs become hot (the
  /// partners join the active set), before this step's force evaluation.
  void reheat(std::uint64_t s) {
    const double tau = dt * static_cast<double>(s - epoch_step);
    newcomers.clear();
    const std::size_t listed = add_keys.size();
    const std::size_t n = act_idx.size();
    auto check = [&](std::size_t k) {
      if (!(act_dev2[k] < std::numeric_limits<double>::infinity())) return;
      const double ex = act.x[k] - refx[k] - rvx[k] * tau, ey = act.y[k] - refy[k] - rvy[k] * tau,
                   ez = act.z[k] - refz[k] - rvz[k] * tau;
      if (!(ex * ex + ey * ey + ez * ez > act_dev2[k])) return;
      act_dev2[k] = std::numeric_limits<double>::infinity();
      heat(act_idx[k]);
    };
    // The kernel's test, in the same order: skipping the blocks where it found no deviation skips only
    // particles this test rejects -- nothing since the kernel moved a reference path but re-references, which
    // leave the particles they move without cold pairs (d = inf). Particles appended since (promotions,
    // re-references) are all checked.
    const std::size_t checked = std::min(dev_block_n, n);
    for_flagged(dev_block, checked, check);
    for (std::size_t k = checked; k < n; ++k) check(k);
    if (add_keys.size() == listed) return;
    ++st.reheats;
    admit(s);
  }

  /// Cold pair q becomes hot (once; not if a member was removed): its key goes to add_keys, its lazy members
  /// to newcomers.
  void heat_pair(std::uint32_t q) {
    if (cold_done[q] != 0) return;
    cold_done[q] = 1;
    const std::uint32_t a = contact::key_first(cold[q]), b = contact::key_second(cold[q]);
    if (alive[a] == 0 || alive[b] == 0) return;
    add_keys.push_back(cold[q]);
    if (slot[a] == kNone) newcomers.push_back(a);
    if (slot[b] == kNone) newcomers.push_back(b);
  }

  /// Active particle i's cold pairs become hot (heat_pair).
  void heat(std::uint32_t i) {
    const std::uint32_t r = cold_slot[i];
    if (r == kNone) return;
    for (std::uint32_t e = cold_off[r]; e < cold_off[r + 1]; ++e) heat_pair(cold_list[e]);
  }

  /// Mid-epoch: active non-cruisers that moved their h in the co-moving frame get a new reference instead of
  /// a full build. For such a particle i at step s: its cold pairs become hot; every particle j with a gap
  /// below h_i' + h_j now is listed (h_i' from its velocity now; j has at most h_j - (what it moved since
  /// its own reference) left, so an unlisted pair cannot close); its reference becomes its position now
  /// (path velocity v0: no cold pairs). Candidates: all active particles; lazy cruisers from the co-moving
  /// grid; lazy non-cruisers from the last build's grid (they moved at most h_j + |v0| t since, in the lab
  /// frame) at their free-flight position. False (a full build instead) for a cruiser or fixed particle.
  bool rereference(std::uint64_t s) {
    const double tau = dt * static_cast<double>(s - epoch_step);
    const Vec3 shift_e = v0 * tau;
    const std::size_t n = act_idx.size();
    flag_moved_far(s);  // one vectorised pass (dense streams have ~10^4 active particles)
    far_slots.clear();
    for (std::size_t k = 0; k < n; ++k) {
      if (hit[k] == 0 || alive[act_idx[k]] == 0) continue;
      if (act_cruiser[k] != 0.0 || act.fixed[k] != 0) return false;
      far_slots.push_back(static_cast<std::uint32_t>(k));
    }
    if (far_slots.empty()) return true;
    // Half-skin of every active particle, for the pair test against each far one below.
    act_h.resize(n);
    for (std::size_t m = 0; m < n; ++m) act_h[m] = hskin(act_idx[m]);
    ++st.rereferences;
    newcomers.clear();
    const Vec3 shift = v0 * (dt * static_cast<double>(s));
    const double lab_drift = norm(v0) * tau + 2.0 * margin;  // lab-frame motion of the co-moving frame since the build
    for (const std::uint32_t k : far_slots) {
      const std::uint32_t i = act_idx[k];
      heat(i);
      const double ri = act.radius_m[k];
      const double hn = std::clamp(norm(act.velocity(k) - v0) * dt * kEpochTargetSteps, 0.5 * skin,
                                   kMaxHalfSkinInSkins * skin);
      half_skin[i] = hn;
      act_h[k] = hn;  // its h for the far particles after it
      const double xi = act.x[k], yi = act.y[k], zi = act.z[k];
      auto test = [&](std::uint32_t j, double xj, double yj, double zj, double hj, double extra) {
        const double ex = xi - xj, ey = yi - yj, ez = zi - zj;
        const double cut = ri + p.radius_m[j] + hn + hj + extra;
        if (ex * ex + ey * ey + ez * ez < cut * cut) {
          add_keys.push_back(i < j ? pair_key(i, j) : pair_key(j, i));
          return true;
        }
        return false;
      };
      // (a) active particles: test's expression over all of them as one vectorised pass, then the hits
      kernels::within_reach(n, xi, yi, zi, ri, hn, act.x.data(), act.y.data(), act.z.data(), act.radius_m.data(),
                            act_h.data(), hit.data());
      for (std::size_t m = 0; m < n; ++m) {
        if (hit[m] == 0) continue;
        const std::uint32_t j = act_idx[m];
        if (m == k || alive[j] == 0 || (p.fixed[j] != 0 && act.fixed[k] != 0)) continue;
        add_keys.push_back(i < j ? pair_key(i, j) : pair_key(j, i));
      }
      // (b) lazy cruisers, co-moving
      const double cut_c = ri + r_cruiser_max + hn + 0.5 * skin + margin;
      for_cruisers_near(xi - shift.x, yi - shift.y, zi - shift.z, cut_c,
                        [&](std::uint32_t j, double jx, double jy, double jz, double) {
                          if (slot[j] != kNone) return;
                          if (test(j, jx + shift.x, jy + shift.y, jz + shift.z, 0.5 * skin, margin)) newcomers.push_back(j);
                        });
      // (c) lazy small non-cruisers of the last build, at their free-flight position now
      auto lazy_nc = [&](std::uint32_t j) {
        if (slot[j] != kNone || alive[j] == 0 || cruiser[j] != 0) return;
        const double t = dt * static_cast<double>(s - tp[j]);
        if (test(j, p.x[j] + p.vx[j] * t, p.y[j] + p.vy[j] * t, p.z[j] + p.vz[j] * t, half_skin[j], margin))
          newcomers.push_back(j);
      };
      {
        const double q[3] = {xi, yi, zi};
        nc_grid.for_near(q, ri + nc_grid.r_max_m() + hn + 2.0 * h_small_max + lab_drift, lazy_nc);
      }
      // (d) the large and fixed non-cruisers of the last build
      for (const std::uint32_t j : large_nc) if (j != i) lazy_nc(j);
      // The new reference: here, now, moving with v0 (its cold pairs are hot, so no path check).
      refx[k] = xi - shift_e.x; refy[k] = yi - shift_e.y; refz[k] = zi - shift_e.z;
      rvx[k] = v0.x; rvy[k] = v0.y; rvz[k] = v0.z;
      act_dev2[k] = std::numeric_limits<double>::infinity();
      const double allow = hn - margin;
      act_allow2[k] = allow * allow;
    }
    admit(s);
    return true;
  }

  /// The end of every partial build (promote, reheat, rereference, wakes, exits): the lazy newcomers, brought
  /// to step s, join the active arrays. The pairs it added wait in add_keys for merge_added_pairs, once per
  /// step before the force evaluation: a dense stream has ~2 partial builds in a step with any, and each merge
  /// moves up to thousands of listed pairs; nothing between them reads the list.
  void admit(std::uint64_t s) {
    std::sort(newcomers.begin(), newcomers.end());
    newcomers.erase(std::unique(newcomers.begin(), newcomers.end()), newcomers.end());
    catch_up(newcomers, s);
    for (const std::uint32_t j : newcomers) append_active(j, s);
  }

  /// The pairs the step's partial builds added (add_keys) merged into the list.
  void merge_added_pairs() {
    if (add_keys.empty()) return;
    std::sort(add_keys.begin(), add_keys.end());
    add_keys.erase(std::unique(add_keys.begin(), add_keys.end()), add_keys.end());
    merge_keys();
    add_keys.clear();
  }

  /// keys += add_keys (sorted, unique; new pairs start with a zero spring), with their local indices. In place:
  /// a partial build adds a few pairs to up to thousands (dense streams), so the listed pairs move up in blocks
  /// and keep their local indices (admit only appends to the active arrays) instead of being copied one by one
  /// and re-indexed.
  void merge_keys() {
    insert_at.clear();
    std::size_t kept = 0, at = 0;
    for (const std::uint64_t key : add_keys) {  // the keys not listed yet, and where each goes
      at = static_cast<std::size_t>(std::lower_bound(keys.begin() + static_cast<std::ptrdiff_t>(at), keys.end(), key) -
                                    keys.begin());
      if (at < keys.size() && keys[at] == key) continue;
      add_keys[kept++] = key;
      insert_at.push_back(at);
    }
    add_keys.resize(kept);
    if (kept == 0) return;
    // Old pair q moves up by the number of keys inserted at or below it.
    for (std::size_t e = 0, i = 0; e < sprung.size(); ++e) {
      while (i < kept && insert_at[i] <= sprung[e]) ++i;
      sprung[e] += static_cast<std::uint32_t>(i);
    }
    const std::size_t n = keys.size(), np = n + kept;
    keys.resize(np);
    spring.resize(np);
    pa.resize(np);
    pb.resize(np);
    contact2.resize(np);
    std::size_t end = n;  // the old pairs [insert_at[i], end) move up by i + 1, the new one i goes below them
    for (std::size_t i = kept; i-- > 0;) {
      const std::size_t from = insert_at[i];
      const auto up = [&](auto& v) {
        std::move_backward(v.begin() + static_cast<std::ptrdiff_t>(from), v.begin() + static_cast<std::ptrdiff_t>(end),
                           v.begin() + static_cast<std::ptrdiff_t>(end + i + 1));
      };
      up(keys);
      up(spring);
      up(pa);
      up(pb);
      up(contact2);
      const std::size_t q = from + i;
      keys[q] = add_keys[i];
      spring[q] = Vec3{};
      pa[q] = slot[contact::key_first(add_keys[i])];
      pb[q] = slot[contact::key_second(add_keys[i])];
      contact2[q] = contact_bound2(pa[q], pb[q]);
      end = from;
    }
    size_pair_outputs(np);
  }

  /// Installs new_keys / new_act (sorted) as the pair list and active set at step s, the start of an epoch:
  /// springs carried over by key (pairs not touching carry zero anyway), active particles gathered.
  void install(std::uint64_t s) {
    new_spring.assign(new_keys.size(), Vec3{});
    {
      std::size_t a = 0, e = 0, kept = 0;
      for (std::size_t q = 0; q < new_keys.size(); ++q) {
        while (a < keys.size() && keys[a] < new_keys[q]) ++a;
        if (a < keys.size() && keys[a] == new_keys[q]) {
          new_spring[q] = spring[a];
          while (e < sprung.size() && sprung[e] < a) ++e;
          if (e < sprung.size() && sprung[e] == a) {
            sprung[kept++] = static_cast<std::uint32_t>(q);
            ++e;
          }
        }
      }
      sprung.resize(kept);
    }
    keys.swap(new_keys);
    spring.swap(new_spring);
    act_idx.swap(new_act);
    n_inert = 0;
    for (std::size_t k = 0; k < act_idx.size(); ++k) slot[act_idx[k]] = static_cast<std::uint32_t>(k);
    gather(p.id, act.id, act_idx); gather(p.material, act.material, act_idx); gather(p.fixed, act.fixed, act_idx);
    gather(p.radius_m, act.radius_m, act_idx); gather(p.mass_kg, act.mass_kg, act_idx);
    gather(p.inv_mass_kg, act.inv_mass_kg, act_idx); gather(p.inv_inertia_kg_m2, act.inv_inertia_kg_m2, act_idx);
    gather(p.x, act.x, act_idx); gather(p.y, act.y, act_idx); gather(p.z, act.z, act_idx);
    gather(p.vx, act.vx, act_idx); gather(p.vy, act.vy, act_idx); gather(p.vz, act.vz, act_idx);
    gather(p.wx, act.wx, act_idx); gather(p.wy, act.wy, act_idx); gather(p.wz, act.wz, act_idx);
    gather(p.fx, act.fx, act_idx); gather(p.fy, act.fy, act_idx); gather(p.fz, act.fz, act_idx);
    gather(p.tx, act.tx, act_idx); gather(p.ty, act.ty, act_idx); gather(p.tz, act.tz, act_idx);
    set_active_flags();
    refx = act.x; refy = act.y; refz = act.z;
    rvx = act.vx; rvy = act.vy; rvz = act.vz;
    act_dev2.assign(act_idx.size(), std::numeric_limits<double>::infinity());  // set by index_cold_pairs
    epoch_step = s;
    set_pairs_local();
  }

  /// Partial build at step s when the only reason to end the epoch is that some active cruisers changed
  /// velocity: they become non-cruisers, and their pairs with cruisers within R_i + R_j + skin are added.
  /// Everything else stays valid: their pairs with non-cruisers were listed at the epoch start (they were
  /// cruisers then), and their displacement is still checked from the epoch start. Newcomers are appended
  /// to the active arrays (the active order is free: sums run in pair order, removals sort).
  void promote(std::uint64_t s) {
    ++st.promotions;
    deflected.clear();
    // The kernel's test, in the same order, in the blocks where it found a deflection (right after it: no
    // particle was appended since, removed ones are no cruisers).
    for_flagged(defl_block, std::min(dev_block_n, act_idx.size()), [&](std::size_t k) {
      if (cruiser_deflected(k)) deflected.push_back(act_idx[k]);
    });
    const Vec3 shift = v0 * (dt * static_cast<double>(s));
    newcomers.clear();
    for (const std::uint32_t c : deflected) {  // queried before any is demoted: pairs among them are found
      const std::uint32_t kc = slot[c];
      const double ax = act.x[kc] - shift.x, ay = act.y[kc] - shift.y, az = act.z[kc] - shift.z;
      const double cut = act.radius_m[kc] + r_cruiser_max + skin + margin;
      for_cruisers_near(ax, ay, az, cut, [&](std::uint32_t j, double jx, double jy, double jz, double rj) {
        if (j == c) return;
        const double ex = ax - jx, ey = ay - jy, ez = az - jz;
        const double c2 = act.radius_m[kc] + rj + skin + margin;
        if (ex * ex + ey * ey + ez * ez < c2 * c2) {
          add_keys.push_back(c < j ? pair_key(c, j) : pair_key(j, c));
          if (slot[j] == kNone) newcomers.push_back(j);
        }
      });
    }
    for (const std::uint32_t c : deflected) {
      drop_cruiser(c);
      nc.push_back(c);
      half_skin[c] = 0.5 * skin;  // its pairs were listed with a cruiser's h; its allowance stays
      act_cruiser[slot[c]] = 0.0;
    }
    admit(s);
  }

  /// Appends lazy particle j (brought to step s) to the active arrays. It has flown at constant velocity
  /// since the epoch start: its reference is where that path was then.
  void append_active(std::uint32_t j, std::uint64_t s) {
    const Vec3 back = p.velocity(j) * (dt * static_cast<double>(s - epoch_step));
    slot[j] = static_cast<std::uint32_t>(act_idx.size());
    act_idx.push_back(j);
    Particles& a = act;
    a.id.push_back(p.id[j]); a.material.push_back(p.material[j]); a.fixed.push_back(p.fixed[j]);
    a.radius_m.push_back(p.radius_m[j]); a.mass_kg.push_back(p.mass_kg[j]);
    a.inv_mass_kg.push_back(p.inv_mass_kg[j]); a.inv_inertia_kg_m2.push_back(p.inv_inertia_kg_m2[j]);
    a.x.push_back(p.x[j]); a.y.push_back(p.y[j]); a.z.push_back(p.z[j]);
    a.vx.push_back(p.vx[j]); a.vy.push_back(p.vy[j]); a.vz.push_back(p.vz[j]);
    a.wx.push_back(p.wx[j]); a.wy.push_back(p.wy[j]); a.wz.push_back(p.wz[j]);
    a.fx.push_back(p.fx[j]); a.fy.push_back(p.fy[j]); a.fz.push_back(p.fz[j]);
    a.tx.push_back(p.tx[j]); a.ty.push_back(p.ty[j]); a.tz.push_back(p.tz[j]);
    refx.push_back(p.x[j] - back.x); refy.push_back(p.y[j] - back.y); refz.push_back(p.z[j] - back.z);
    rvx.push_back(p.vx[j]); rvy.push_back(p.vy[j]); rvz.push_back(p.vz[j]);
    act_dev2.push_back(dev_allow2(j));
    act_contacts.push_back(0);
    act_free.emplace_back(); act_cruiser.emplace_back(); act_allow2.emplace_back();
    set_flags(act_idx.size() - 1);
  }

  /// Per active particle: the body-force mask and the cruiser flag of the kernels.
  void set_active_flags() {
    const std::size_t n = act_idx.size();
    act_free.resize(n);
    act_cruiser.resize(n);
    act_contacts.resize(n);
    act_allow2.resize(n);
    for (std::size_t k = 0; k < n; ++k) set_flags(k);
  }

  void set_flags(std::size_t k) {
    act_free[k] = act.fixed[k] != 0 ? 0.0 : 1.0;
    act_cruiser[k] = cruiser[act_idx[k]] != 0 ? 1.0 : 0.0;
    const double allow = hskin(act_idx[k]) - margin;
    act_allow2[k] = allow * allow;
  }

  [[nodiscard]] kernels::ActiveArrays view() {
    kernels::ActiveArrays a;
    a.n = act_idx.size();
    a.x = act.x.data(); a.y = act.y.data(); a.z = act.z.data();
    a.vx = act.vx.data(); a.vy = act.vy.data(); a.vz = act.vz.data();
    a.wx = act.wx.data(); a.wy = act.wy.data(); a.wz = act.wz.data();
    a.fx = act.fx.data(); a.fy = act.fy.data(); a.fz = act.fz.data();
    a.tx = act.tx.data(); a.ty = act.ty.data(); a.tz = act.tz.data();
    a.inv_mass = act.inv_mass_kg.data(); a.inv_inertia = act.inv_inertia_kg_m2.data();
    a.free_flag = act_free.data(); a.cruiser_flag = act_cruiser.data();
    a.refx = refx.data(); a.refy = refy.data(); a.refz = refz.data();
    a.allow2 = act_allow2.data();
    a.rvx = rvx.data(); a.rvy = rvy.data(); a.rvz = rvz.data();
    a.dev2 = act_dev2.data();
    return a;
  }

  /// The per-pair outputs of the force evaluation sized for np listed pairs (touch cleared).
  void size_pair_outputs(std::size_t np) {
    touch.assign(np, 0);
    touching.resize(np);
    for (auto* v : {&pfx, &pfy, &pfz, &tix, &tiy, &tiz, &tjx, &tjy, &tjz}) v->resize(np);
  }

  /// (R_a + R_b)^2 of active particles a, b: contact::make_geometry's bound, with its rounding.
  [[nodiscard]] double contact_bound2(std::uint32_t a, std::uint32_t b) const {
    const double radsum = act.radius_m[a] + act.radius_m[b];
    return radsum * radsum;
  }

  /// Local indices of the pairs (keys ascending: each particle's pairs in ascending partner index, the
  /// reference's summation order) and per-pair outputs.
  void set_pairs_local() {
    const std::size_t np = keys.size();
    pa.resize(np);
    pb.resize(np);
    contact2.resize(np);
    for (std::size_t q = 0; q < np; ++q) {
      pa[q] = slot[contact::key_first(keys[q])];
      pb[q] = slot[contact::key_second(keys[q])];
      contact2[q] = contact_bound2(pa[q], pb[q]);
    }
    size_pair_outputs(np);
  }

  // ---------------------------------------------------------------- per step

  /// The reference's force evaluation, on the listed pairs only: the overlap test of every listed pair in one
  /// vectorised pass, the contact model on the touching ones, and their forces added to both particles in
  /// ascending pair order -- for each particle that is ascending partner index, the reference's order.
  void evaluate_forces(double spring_dt) {
    const std::size_t np = keys.size();
    const kernels::ActiveArrays av = view();
    kernels::clear_sums(av, act_contacts.data());
    const std::size_t nt_pairs = kernels::touching_pairs(np, pa.data(), pb.data(), act.x.data(), act.y.data(),
                                                         act.z.data(), contact2.data(), touch.data(),
                                                         touching.data());
    // The reference's rule: springs are zero while apart.
    if (sprung_all) {
      for (std::size_t q = 0; q < np; ++q) {
        if (touch[q] == 0) spring[q] = Vec3{};
      }
    } else {
      for (const std::uint32_t q : sprung) {
        if (touch[q] == 0) spring[q] = Vec3{};
      }
    }
    const Particles& a = act;
    auto pair = [&](std::size_t q) {
      const std::uint32_t i = pa[q], j = pb[q];
      const contact::SphereState si{a.position(i), a.velocity(i), a.angular_velocity(i), a.radius_m[i]};
      const contact::SphereState sj{a.position(j), a.velocity(j), a.angular_velocity(j), a.radius_m[j]};
      contact::ContactGeometry g;
      contact::make_geometry(si, sj, g);  // touching: the same test as touching_pairs
      const auto& params = pair_table[pair_index(a.material[i], a.material[j], n_materials)];
      const double m_eff = contact::effective_mass(a.mass_kg[i], a.mass_kg[j]);
      const contact::PairForce f = Model::compute(g, m_eff, params, spring_dt, spring[q]);
      pfx[q] = f.force_on_i_N.x; pfy[q] = f.force_on_i_N.y; pfz[q] = f.force_on_i_N.z;
      tix[q] = f.torque_on_i_N_m.x; tiy[q] = f.torque_on_i_N_m.y; tiz[q] = f.torque_on_i_N_m.z;
      tjx[q] = f.torque_on_j_N_m.x; tjy[q] = f.torque_on_j_N_m.y; tjz[q] = f.torque_on_j_N_m.z;
    };
    auto add = [&](std::size_t q) {
      const std::uint32_t i = pa[q], j = pb[q];
      act.fx[i] += pfx[q]; act.fy[i] += pfy[q]; act.fz[i] += pfz[q];
      act.tx[i] += tix[q]; act.ty[i] += tiy[q]; act.tz[i] += tiz[q];
      act.fx[j] -= pfx[q]; act.fy[j] -= pfy[q]; act.fz[j] -= pfz[q];
      act.tx[j] += tjx[q]; act.ty[j] += tjy[q]; act.tz[j] += tjz[q];
      ++act_contacts[i];
      ++act_contacts[j];
    };
    // On the calling thread, like the whole step (see advance()); the sums in ascending pair order.
    for (std::size_t e = 0; e < nt_pairs; ++e) {
      pair(touching[e]);
      add(touching[e]);
    }
    sprung.assign(touching.begin(), touching.begin() + static_cast<std::ptrdiff_t>(nt_pairs));
    sprung_all = false;
    read_fixed_contacts();
  }

  void read_fixed_contacts() {
    fixed_contacts.assign(fixed_index.size(), 0);
    for (std::size_t k = 0; k < fixed_index.size(); ++k) {
      const std::uint32_t i = slot[fixed_index[k]];
      if (i != kNone) fixed_contacts[k] = act_contacts[i];
    }
  }

  /// Contact counts from `touch` (after a resume sets it from the saved history).
  void count_fixed_contacts() {
    std::fill(act_contacts.begin(), act_contacts.end(), 0u);
    for (std::size_t q = 0; q < keys.size(); ++q) {
      if (touch[q] != 0) { ++act_contacts[pa[q]]; ++act_contacts[pb[q]]; }
    }
    read_fixed_contacts();
  }

  /// Removes active free particles outside the bounds (lazy ones never are: see exit_step), as the
  /// reference does: the removed momentum is summed in ascending setup index (the reference's internal
  /// order). A removed particle's slot stays in the active arrays until the next build, inert (no pairs,
  /// not free, moving with v0 so its co-moving displacement stays put); only its pairs are dropped.
  /// Called right after the step's kick_drift_check: only the blocks where it found a particle outside
  /// are visited (the same test; in dense streams a full scan at every removal was ~2 % of a run).
  void remove_outside(std::uint64_t s) {
    const std::size_t n = dev_block_n;
    const Bounds& b = setup.bounds;
    gone.clear();
    for_flagged(out_block, n, [&](std::size_t k) {
      if (act_free[k] == 0.0) return;
      const bool inside = act.x[k] >= b.lo.x && act.x[k] <= b.hi.x && act.y[k] >= b.lo.y && act.y[k] <= b.hi.y &&
                          act.z[k] >= b.lo.z && act.z[k] <= b.hi.z;
      if (!inside) gone.push_back(static_cast<std::uint32_t>(k));
    });
    if (gone.empty()) return;
    std::sort(gone.begin(), gone.end(), [&](std::uint32_t a, std::uint32_t c) { return act_idx[a] < act_idx[c]; });
    for (const std::uint32_t k : gone) {
      ++removed;
      removed_momentum += act.mass_kg[k] * act.velocity(k);
      const std::uint32_t i = act_idx[k];
      drop_cruiser(i);
      alive[i] = 0;
      --n_alive;
      ++n_inert;
      slot[i] = kNone;
      tp[i] = s;
      act_free[k] = 0.0;
      act_cruiser[k] = 0.0;
      act_dev2[k] = std::numeric_limits<double>::infinity();  // its cold pairs died with it
      act_allow2[k] = std::numeric_limits<double>::infinity();  // and it no longer ends the epoch
      act.vx[k] = v0.x; act.vy[k] = v0.y; act.vz[k] = v0.z;
      act.wx[k] = 0.0; act.wy[k] = 0.0; act.wz[k] = 0.0;
      act.fx[k] = 0.0; act.fy[k] = 0.0; act.fz[k] = 0.0;
      act.tx[k] = 0.0; act.ty[k] = 0.0; act.tz[k] = 0.0;
    }
    std::size_t w = 0, e = 0, kept = 0;
    for (std::size_t q = 0; q < keys.size(); ++q) {
      const bool sprung_q = e < sprung.size() && sprung[e] == q;
      e += sprung_q ? 1 : 0;
      if (alive[contact::key_first(keys[q])] == 0 || alive[contact::key_second(keys[q])] == 0) continue;
      if (sprung_q) sprung[kept++] = static_cast<std::uint32_t>(w);
      keys[w] = keys[q];
      spring[w] = spring[q];
      ++w;
    }
    sprung.resize(kept);
    if (w == keys.size()) return;  // no pair dropped: pa, pb (slots) are unchanged
    keys.resize(w);
    spring.resize(w);
    set_pairs_local();
  }

  /// hit[k] := 1 where active particle k moved more than its allowance in the co-moving frame since the epoch
  /// start at step s (kick_drift_check's test), else 0.
  void flag_moved_far(std::uint64_t s) {
    const Vec3 shift = v0 * (dt * static_cast<double>(s - epoch_step));
    hit.resize(act_idx.size());
    kernels::moved_far_flags(act_idx.size(), act.x.data(), act.y.data(), act.z.data(), refx.data(), refy.data(),
                             refz.data(), act_allow2.data(), shift, hit.data());
  }

  /// What the epoch needs at step s (the kernel's checks, over the arrays as they are): kFull (deadline, or a
  /// path deviation growing too fast), kDeflected (an active cruiser changed velocity), kMovedFar.
  static constexpr int kFull = 1, kDeflected = 2, kMovedFar = 4;
  [[nodiscard]] int epoch_over(std::uint64_t s) {
    if (s >= deadline) return kFull;
    const std::size_t n = act_idx.size();
    int why = 0;
    flag_moved_far(s);
    if (std::find(hit.begin(), hit.end(), std::uint8_t{1}) != hit.end()) why |= kMovedFar;
    const double growth = 0.25 * kColdMarginInSkins * skin / dt;
    for (std::size_t k = 0; k < n; ++k) {
      if (!(act_dev2[k] < std::numeric_limits<double>::infinity())) continue;
      const double wx = act.vx[k] - rvx[k], wy = act.vy[k] - rvy[k], wz = act.vz[k] - rvz[k];
      if (wx * wx + wy * wy + wz * wz > growth * growth) return kFull;  // a deviation could outgrow the margin
    }
    for (std::size_t k = 0; k < n; ++k) {
      if (cruiser_deflected(k)) why |= kDeflected;
    }
    return why;
  }

  // Every step runs on the calling thread: a step is a few microseconds of work for a few hundred active
  // particles (paper cases) to ~200 us for ~10^4 (dense streams), and OpenMP regions per step (kick, drift,
  // pair loop) made a dense d_b = 15 d_s run 1.8-2.6x slower on two threads than on one, even at nice -20
  // beside another process (libgomp's barrier spinning; measured in session 7, docs/PERFORMANCE.md "Threads").
  void advance() {
    const std::uint64_t s = step + 1;
    kernels::FirstHalfParams fp;
    fp.half_dt_s = 0.5 * dt;
    fp.dt_s = dt;
    fp.g_m_s2 = setup.body_acceleration_m_s2;
    fp.shift_m = v0 * (dt * static_cast<double>(s - epoch_step));
    fp.v0_m_s = v0;
    fp.tau_s = dt * static_cast<double>(s - epoch_step);
    const double step_growth = 0.25 * kColdMarginInSkins * skin;
    fp.max_step2 = step_growth * step_growth;
    fp.lo_m = setup.bounds.lo;
    fp.hi_m = setup.bounds.hi;
    fp.pending_kick = kick_pending;
    kick_pending = false;
    kernels::ActiveArrays av = view();
    dev_block.resize((av.n + kernels::kDeviationBlock - 1) / kernels::kDeviationBlock);
    out_block.resize(dev_block.size());
    defl_block.resize(dev_block.size());
    av.deviated_block = dev_block.data();
    av.outside_block = out_block.data();
    av.deflected_block = defl_block.data();
    dev_block_n = av.n;
    const kernels::FirstHalf fh = kernels::kick_drift_check(av, fp);
    int why = 0;
    if (fh.outside) {
      remove_outside(s);
      // A removed particle is made inert (never far, deflected or deviating), so a removal can only clear
      // the kernel's findings: without any, the scans of epoch_over are skipped (dense streams remove a
      // particle every few steps).
      const bool found = fh.moved_far || fh.cruiser_deflected || fh.too_fast;
      why = found ? epoch_over(s) : (s >= deadline ? kFull : 0);
    } else {
      why = (s >= deadline || fh.too_fast ? kFull : 0) | (fh.cruiser_deflected ? kDeflected : 0) |
            (fh.moved_far ? kMovedFar : 0);
    }
    if (fh.too_fast) why |= kFull;
    const bool check_paths = fh.deviated || fh.outside;
    if ((why & kFull) != 0 || ((why & kDeflected) != 0 && !kPromote)) {
      rebuild(s);
    } else {
      if ((why & kDeflected) != 0) promote(s);
      if ((why & kMovedFar) != 0 && !rereference(s)) {
        rebuild(s);
      } else if (check_paths || (why & kMovedFar) != 0) {
        reheat(s);
      }
    }
    if (s >= next_activation) activate_exiting(s);
    if (s >= next_wake) wake_pairs(s);
    merge_added_pairs();
    evaluate_forces(dt);
    // The reference integrator's second half kick (integrate/velocity_verlet.cpp) on the active particles is
    // left to the next step's kernel (the same expressions, so the same bits); until then vel() and ang()
    // add it for whoever reads the state.
    kick_pending = true;
    step = s;
    st.active_steps += act_idx.size() - n_inert;
    st.pair_steps += keys.size();
  }

  void finish_setup() {
    cruiser_bits.assign((p.size() + 63) / 64, 0);
    for (std::uint32_t i = 0; i < p.size(); ++i) {
      if (p.fixed[i] != 0) continue;
      if (lazy_ok && p.fx[i] == 0.0 && p.fy[i] == 0.0 && p.fz[i] == 0.0 && p.tx[i] == 0.0 && p.ty[i] == 0.0 &&
          p.tz[i] == 0.0 && p.vx[i] == v0.x && p.vy[i] == v0.y && p.vz[i] == v0.z) {
        cruiser[i] = 1;
        cruiser_bits[i >> 6] |= std::uint64_t{1} << (i & 63);
      }
    }
    for (std::uint32_t i = 0; i < p.size(); ++i) {
      if (cruiser[i] == 0) nc.push_back(i);
    }
    regrid(step);
    rebuild(step);
  }

  /// Brings every lazy particle to the current step (exports).
  void catch_up_all() {
    scratch.clear();
    std::vector<std::uint32_t> all;
    for (std::uint32_t i = 0; i < p.size(); ++i) {
      if (alive[i] != 0 && slot[i] == kNone) all.push_back(i);
    }
    catch_up(all, step);
  }

  // Current values of particle i.
  [[nodiscard]] Vec3 pos(std::uint32_t i) const { return slot[i] == kNone ? p.position(i) : act.position(slot[i]); }
  [[nodiscard]] Vec3 vel(std::uint32_t i) const {
    const std::uint32_t k = slot[i];
    if (k == kNone) return p.velocity(i);
    if (!kick_pending) return act.velocity(k);
    const double hd = 0.5 * dt;  // the kernel's expressions (kick_drift_check): the same bits
    const Vec3& g = setup.body_acceleration_m_s2;
    const double im = act.inv_mass_kg[k], fr = act_free[k];
    return {act.vx[k] + hd * (act.fx[k] * im + g.x * fr), act.vy[k] + hd * (act.fy[k] * im + g.y * fr),
            act.vz[k] + hd * (act.fz[k] * im + g.z * fr)};
  }
  [[nodiscard]] Vec3 ang(std::uint32_t i) const {
    const std::uint32_t k = slot[i];
    if (k == kNone) return p.angular_velocity(i);
    if (!kick_pending) return act.angular_velocity(k);
    const double hd = 0.5 * dt, ii = act.inv_inertia_kg_m2[k];
    return {act.wx[k] + hd * act.tx[k] * ii, act.wy[k] + hd * act.ty[k] * ii, act.wz[k] + hd * act.tz[k] * ii};
  }
  [[nodiscard]] Vec3 force(std::uint32_t i) const { return slot[i] == kNone ? p.force(i) : act.force(slot[i]); }
  [[nodiscard]] Vec3 torque(std::uint32_t i) const { return slot[i] == kNone ? p.torque(i) : act.torque(slot[i]); }

  [[nodiscard]] ParticleState export_particles() {
    catch_up_all();
    std::vector<std::uint32_t> ids;
    ids.reserve(n_alive);
    for (std::uint32_t i = 0; i < p.size(); ++i) {
      if (alive[i] != 0) ids.push_back(i);
    }
    return state_of(ids);
  }

  /// See FastSimulation::particles_near: the candidates brought up to date exactly, tested on their exact
  /// positions and copied into `out` (its capacity kept), chunk by chunk: each chunk's arrays are read by the
  /// catch-up and read again by the test and the copy while still in cache.
  void export_near(const Vec3& c, double half, ParticleState& out) {
    near_candidates(c, half, true);
    const std::size_t n = near_ids.size();
    resize_sample(out, n);
    std::size_t kept = 0;
    for (std::size_t first = 0; first < n; first += kNearChunk) {
      const std::uint32_t* ids = near_ids.data() + first;
      const std::size_t m = std::min(kNearChunk, n - first);
      // The lazy ones behind, cruisers apart: their blocks skip the axes along which v0 is zero.
      std::uint32_t behind[2][kNearChunk];
      std::size_t nb[2] = {0, 0};
      for (std::size_t k = 0; k < m; ++k) {
        const std::uint32_t i = ids[k];
        if (slot[i] == kNone && tp[i] < step) {
          const int b = cruiser[i] != 0 ? 1 : 0;
          behind[b][nb[b]++] = i;
        }
      }
      for (int b = 0; b < 2; ++b) st.caught_up_steps += advance_free_flight(free_flight(), behind[b], nb[b], step, dt);
      for (std::size_t k = 0; k < m; ++k) {
        const std::uint32_t i = ids[k], a = slot[i];
        const double r = p.radius_m[i];
        if (a == kNone) {  // lazy: p holds its state at this step
          if (!(cube_distance(p.x[i], p.y[i], p.z[i], c) < half + r)) continue;
          out.position_m[kept] = p.position(i);
          out.velocity_m_s[kept] = p.velocity(i);
          out.angular_velocity_rad_s[kept] = p.angular_velocity(i);
        } else {
          if (!(cube_distance(act.x[a], act.y[a], act.z[a], c) < half + r)) continue;
          out.position_m[kept] = act.position(a);
          out.velocity_m_s[kept] = vel(i);
          out.angular_velocity_rad_s[kept] = ang(i);
        }
        out.id[kept] = p.id[i];
        out.material[kept] = p.material[i];
        out.diameter_m[kept] = 2.0 * r;
        out.density_kg_m3[kept] = setup.materials[p.material[i]].density_kg_m3;
        out.fixed[kept] = p.fixed[i];
        ++kept;
      }
    }
    resize_sample(out, kept);
  }

  /// See FastSimulation::particles_near_later: the active particles near the cube and copies of the lazy
  /// non-cruisers that may be near, handed over now; the lazy cruisers are the sampler's (made at the first
  /// call from the cruisers as they are now).
  [[nodiscard]] std::function<ParticleState()> export_near_later(const Vec3& c, double half) {
    if (!sampler) {
      sampler = make_sampler();
      handed_tp.assign(p.size(), std::numeric_limits<std::uint64_t>::max());
    }
    near_candidates(c, half, false);
    auto ho = std::make_shared<NearHandover>();
    ho->step = step;
    ho->centre_m = c;
    ho->half_m = half;
    // Filled by index, then cut to size (push_back per particle was a call per particle here).
    std::size_t n_new = 0, n_lazy = 0, n_active = 0;
    ho->lazy_index.resize(near_ids.size());
    ho->lazy_tp.resize(near_ids.size());
    ho->active_index.resize(near_ids.size());
    for (const std::uint32_t i : near_ids) {
      const std::uint32_t a = slot[i];
      if (a == kNone) {
        ho->lazy_index[n_lazy] = i;
        ho->lazy_tp[n_lazy++] = tp[i];
        n_new += handed_tp[i] != tp[i] ? 1 : 0;
      } else if (cube_distance(act.x[a], act.y[a], act.z[a], c) < half + p.radius_m[i]) {
        ho->active_index[n_active++] = i;
      }
    }
    ho->lazy_index.resize(n_lazy);
    ho->lazy_tp.resize(n_lazy);
    ho->active_index.resize(n_active);
    ho->active = state_of(ho->active_index);
    // A lazy particle's state at its tp is its state at that step, whenever read: only new ones are copied.
    ho->lazy_new.resize(n_new);
    std::size_t k = 0;
    for (const std::uint32_t i : ho->lazy_index) {
      if (handed_tp[i] == tp[i]) continue;
      copy_lazy(i, ho->lazy_new, k++);
      handed_tp[i] = tp[i];
    }
    ho->lazy_cruisers = cruiser_bits;
    for (const std::uint32_t i : act_idx) ho->lazy_cruisers[i >> 6] &= ~(std::uint64_t{1} << (i & 63));
    return [sm = sampler, ho]() { return sm->finish(*ho); };
  }

  /// Lazy particle i's free-flight state (valid at tp[i]) into entry k of f.
  void copy_lazy(std::uint32_t i, FreeFlightCopies& f, std::size_t k) const {
    f.index[k] = i;
    f.id[k] = p.id[i];
    f.material[k] = p.material[i];
    f.fixed[k] = p.fixed[i];
    f.radius_m[k] = p.radius_m[i];
    f.density_kg_m3[k] = setup.materials[p.material[i]].density_kg_m3;
    f.x[k] = p.x[i]; f.y[k] = p.y[i]; f.z[k] = p.z[i];
    f.vx[k] = p.vx[i]; f.vy[k] = p.vy[i]; f.vz[k] = p.vz[i];
    f.wx[k] = p.wx[i]; f.wy[k] = p.wy[i]; f.wz[k] = p.wz[i];
    f.tp[k] = tp[i];
  }

  /// The sampler of export_near_later, with a copy of the cruisers now (lazy ones at their tp, active ones at
  /// this step).
  [[nodiscard]] std::shared_ptr<LaterSampler> make_sampler() const {
    std::size_t n = 0;
    for (std::uint32_t i = 0; i < p.size(); ++i) n += cruiser[i] != 0 && alive[i] != 0 ? 1 : 0;
    FreeFlightCopies cs;
    cs.resize(n);
    std::size_t k = 0;
    for (std::uint32_t i = 0; i < p.size(); ++i) {
      if (cruiser[i] == 0 || alive[i] == 0) continue;
      copy_lazy(i, cs, k);
      const std::uint32_t a = slot[i];
      if (a != kNone) {
        // An active cruiser's force is zero (else it is dropped at its next kick, before it can be lazy again):
        // its pending half kick adds +0, which its last kick did already.
        cs.x[k] = act.x[a]; cs.y[k] = act.y[a]; cs.z[k] = act.z[a];
        cs.vx[k] = act.vx[a]; cs.vy[k] = act.vy[a]; cs.vz[k] = act.vz[a];
        cs.wx[k] = act.wx[a]; cs.wy[k] = act.wy[a]; cs.wz[k] = act.wz[a];
        cs.tp[k] = step;
      }
      ++k;
    }
    return std::make_shared<LaterSampler>(std::move(cs), p.size(), v0, dt, margin);
  }

  /// near_ids := candidates for the particles whose sphere reaches into the cube of half-edge `half` around c
  /// (max |x - c| < half + R), ascending setup index, not brought up to date: active particles, lazy
  /// non-cruisers by their free-flight position, and (if `lazy_cruisers`) lazy cruisers from the co-moving
  /// grid.
  void near_candidates(const Vec3& c, double half, bool lazy_cruisers) {
    // Each candidate by its own radius (the largest one, the big sphere's, gave paper_db10's samples 1.5x the
    // candidates they keep); 2 margin: the extrapolation's and the co-moving grid's rounding (far below it).
    const double slack = 2.0 * margin;
    // Ascending setup index (the order of particles()) without sorting: a bit per particle, read out at the end.
    near_bits.assign((p.size() + 63) / 64, 0);
    const auto take = [this](std::uint32_t i) { near_bits[i >> 6] |= std::uint64_t{1} << (i & 63); };
    for (std::size_t k = 0; k < act_idx.size(); ++k) {
      if (alive[act_idx[k]] != 0 && cube_distance(act.x[k], act.y[k], act.z[k], c) < half + act.radius_m[k] + slack)
        take(act_idx[k]);
    }
    for (const std::uint32_t i : nc) {
      if (alive[i] == 0 || slot[i] != kNone) continue;
      const double t = dt * static_cast<double>(step - tp[i]);
      if (cube_distance(p.x[i] + p.vx[i] * t, p.y[i] + p.vy[i] * t, p.z[i] + p.vz[i] * t, c) <
          half + p.radius_m[i] + slack)
        take(i);
    }
    if (lazy_cruisers) {
      // By their co-moving grid positions (q = x - v0 dt s, off by the rounding bound at most).
      const Vec3 shift = v0 * (dt * static_cast<double>(step));
      const Vec3 q = c - shift;
      const double cut = half + slack + rounding_bound(step);
      for_cruisers_near(q.x, q.y, q.z, cut + r_cruiser_max, [&](std::uint32_t j, double x, double y, double z, double r) {
        if (cube_distance(x, y, z, q) < cut + r && slot[j] == kNone) take(j);
      });
    }
    std::size_t n = 0;
    for (const std::uint64_t w : near_bits) n += static_cast<std::size_t>(std::popcount(w));
    near_ids.resize(n);
    std::size_t k = 0;
    for (std::size_t w = 0; w < near_bits.size(); ++w) {
      for (std::uint64_t b = near_bits[w]; b != 0; b &= b - 1)
        near_ids[k++] = static_cast<std::uint32_t>(64 * w + static_cast<std::size_t>(std::countr_zero(b)));
    }
  }

  /// The particles `ids` as a ParticleState, filled by index (a sample holds ~10^4: no push_back per field).
  [[nodiscard]] ParticleState state_of(const std::vector<std::uint32_t>& ids) const {
    const std::size_t n = ids.size();
    ParticleState s;
    resize_sample(s, n);
    for (std::size_t k = 0; k < n; ++k) {
      const std::uint32_t i = ids[k];
      s.id[k] = p.id[i];
      s.material[k] = p.material[i];
      s.diameter_m[k] = 2.0 * p.radius_m[i];
      s.density_kg_m3[k] = setup.materials[p.material[i]].density_kg_m3;
      s.fixed[k] = p.fixed[i];
      s.position_m[k] = pos(i);
      s.velocity_m_s[k] = vel(i);
      s.angular_velocity_rad_s[k] = ang(i);
    }
    return s;
  }
  std::vector<std::uint32_t> near_ids;
};

FastSimulation::FastSimulation(const SimulationSetup& setup) : impl_(std::make_unique<Impl>(setup)) {
  Impl& m = *impl_;
  m.fixed_index = detail::load_setup(m.p, setup);
  const std::size_t n = setup.particles.size();
  m.init_flags(n);
  m.choose_v0();
  m.finish_setup();
  m.evaluate_forces(0.0);  // set-up evaluation: springs are not advanced
}

FastSimulation::FastSimulation(const SimulationSetup& setup, const EngineState& state)
    : impl_(std::make_unique<Impl>(setup)) {
  Impl& m = *impl_;
  detail::LoadedState loaded = detail::load_state(m.p, setup, state);
  m.fixed_index = std::move(loaded.fixed_index);
  const auto& index = loaded.index;
  const std::size_t n = m.p.id.size();
  auto bad = [](const std::string& what) { throw InvalidArgument("engine state: " + what); };
  m.step = state.step;
  m.removed = state.removed;
  m.removed_momentum = state.removed_momentum_kg_m_s;
  m.init_flags(n);
  m.choose_v0();
  m.finish_setup();
  for (const ContactHistoryEntry& hst : state.history) {
    const auto a = index.find(hst.id_a), b = index.find(hst.id_b);
    if (a == index.end() || b == index.end())
      bad("history entry (" + std::to_string(hst.id_a) + ", " + std::to_string(hst.id_b) + ") names an unknown id");
    const std::uint64_t key = contact::pair_key(std::min(a->second, b->second), std::max(a->second, b->second));
    const auto it = std::lower_bound(m.keys.begin(), m.keys.end(), key);
    if (it == m.keys.end() || *it != key)
      bad("history entry (" + std::to_string(hst.id_a) + ", " + std::to_string(hst.id_b) + ") is not a contact");
    const auto q = static_cast<std::size_t>(it - m.keys.begin());
    m.spring[q] = hst.spring_m;
    m.touch[q] = 1;
  }
  m.sprung_all = true;  // the springs just read: the next evaluation checks every pair
  m.count_fixed_contacts();
}

FastSimulation::~FastSimulation() = default;
FastSimulation::FastSimulation(FastSimulation&&) noexcept = default;
FastSimulation& FastSimulation::operator=(FastSimulation&&) noexcept = default;

void FastSimulation::step() { impl_->advance(); }
void FastSimulation::advance(std::uint64_t n) {
  for (std::uint64_t k = 0; k < n; ++k) impl_->advance();
}

std::uint64_t FastSimulation::step_count() const { return impl_->step; }
double FastSimulation::time_s() const { return static_cast<double>(impl_->step) * impl_->setup.time_step_s; }
std::size_t FastSimulation::particle_count() const {
  return impl_->n_alive;
}
std::size_t FastSimulation::fixed_count() const { return impl_->fixed_index.size(); }

Vec3 FastSimulation::fixed_force_N(std::size_t k) const {
  if (k >= impl_->fixed_index.size())
    throw InvalidArgument("fixed_force_N: k = " + std::to_string(k) + " must be < fixed_count() = " +
                          std::to_string(impl_->fixed_index.size()));
  return impl_->force(impl_->fixed_index[k]);
}

std::size_t FastSimulation::fixed_contacts(std::size_t k) const {
  if (k >= impl_->fixed_index.size())
    throw InvalidArgument("fixed_contacts: k = " + std::to_string(k) + " must be < fixed_count() = " +
                          std::to_string(impl_->fixed_index.size()));
  return impl_->fixed_contacts[k];
}

std::uint64_t FastSimulation::removed_count() const { return impl_->removed; }
Vec3 FastSimulation::removed_momentum_kg_m_s() const { return impl_->removed_momentum; }
ParticleState FastSimulation::particles() const { return impl_->export_particles(); }
ParticleState FastSimulation::particles_near(const Vec3& centre, double half_m) const {
  ParticleState s;
  impl_->export_near(centre, half_m, s);
  return s;
}
void FastSimulation::particles_near(const Vec3& centre, double half_m, ParticleState& out) const {
  impl_->export_near(centre, half_m, out);
}
std::function<ParticleState()> FastSimulation::particles_near_later(const Vec3& centre, double half_m) const {
  return impl_->export_near_later(centre, half_m);
}

EngineState FastSimulation::state() const {
  Impl& m = *impl_;
  EngineState s;
  s.particles = m.export_particles();
  for (std::uint32_t i = 0; i < m.p.size(); ++i) {
    if (m.alive[i] == 0) continue;
    s.force_N.push_back(m.force(i));
    s.torque_N_m.push_back(m.torque(i));
  }
  for (std::size_t q = 0; q < m.keys.size(); ++q) {
    if (m.touch[q] == 0) continue;
    const std::uint64_t a = m.p.id[contact::key_first(m.keys[q])], b = m.p.id[contact::key_second(m.keys[q])];
    s.history.push_back({std::min(a, b), std::max(a, b), m.spring[q]});
  }
  s.step = m.step;
  s.time_s = time_s();
  s.removed = m.removed;
  s.removed_momentum_kg_m_s = m.removed_momentum;
  return s;
}

std::vector<std::pair<std::uint64_t, std::uint64_t>> FastSimulation::contact_pairs() const {
  const Impl& m = *impl_;
  std::vector<std::pair<std::uint64_t, std::uint64_t>> out;
  for (std::size_t q = 0; q < m.keys.size(); ++q) {
    if (m.touch[q] == 0) continue;
    const std::uint64_t a = m.p.id[contact::key_first(m.keys[q])], b = m.p.id[contact::key_second(m.keys[q])];
    out.emplace_back(std::min(a, b), std::max(a, b));
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<ListedPair> FastSimulation::listed_pairs() const {
  const Impl& m = *impl_;
  const auto where = [&](std::uint32_t i) {
    if (m.slot[i] != kNone) return m.act.position(m.slot[i]);
    return m.p.position(i) + m.p.velocity(i) * (m.dt * static_cast<double>(m.step - m.tp[i]));
  };
  std::vector<ListedPair> out;
  for (const auto* list : {&m.keys, &m.cold}) {
    for (std::size_t q = 0; q < list->size(); ++q) {
      const std::uint32_t a = contact::key_first((*list)[q]), b = contact::key_second((*list)[q]);
      if (m.alive[a] == 0 || m.alive[b] == 0) continue;
      const bool hot = list == &m.keys;
      if (!hot && m.cold_done[q] != 0) continue;  // re-heated: listed among the hot ones
      out.push_back({m.p.id[a], m.p.id[b], where(a), where(b), hot, hot ? m.spring[q] : Vec3{}});
    }
  }
  return out;
}

std::uint64_t FastSimulation::neighbor_builds() const { return impl_->builds; }
FastStats FastSimulation::stats() const {
  FastStats st = impl_->st;
  st.active = impl_->act_idx.size();
  st.pairs = impl_->keys.size();
  st.cruisers = 0;
  for (std::size_t i = 0; i < impl_->p.size(); ++i)
    st.cruisers += (impl_->cruiser[i] != 0 && impl_->alive[i] != 0) ? 1 : 0;
  return st;
}

}  // namespace ssdrag::dem::fast

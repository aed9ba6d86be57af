// The averaging in the run file: layout, consistency with the stored per-step force, recomputation from
// /cv_samples and from snapshots, atomic replacement.
#include <gtest/gtest.h>

#include <algorithm>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>

#include "dem/averaging/run_file.hpp"
#include "dem/case/case_error.hpp"
#include "ssdrag/error.hpp"
#include "synthetic_file.hpp"

namespace av = ssdrag::dem::averaging;
namespace sy = synthetic;
namespace fs = std::filesystem;

namespace {

fs::path temp_dir() { return fs::temp_directory_path() / ("ssdrag-avg-" + std::to_string(::getpid())); }

std::string temp_path(const std::string& name) {
  fs::create_directories(temp_dir());
  return (temp_dir() / name).string();
}

/// Removes this process's temporary directory at the end.
class RemoveTempDir : public testing::Environment {
 public:
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(temp_dir(), ec);
  }
};
[[maybe_unused]] testing::Environment* const remove_temp_dir = testing::AddGlobalTestEnvironment(new RemoveTempDir);

}  // namespace

TEST(RunFile, LayoutAndConsistencyWithStoredForce) {
  const std::string path = temp_path("layout.h5");
  const av::Results r = sy::write_run_file(path);
  const auto omega = sy::h5_read(path, "/averaging/omega");
  ASSERT_EQ(omega.size(), r.omega.size());
  for (std::size_t k = 0; k < omega.size(); ++k) {
    if (std::isnan(r.omega[k])) EXPECT_TRUE(std::isnan(omega[k])); else EXPECT_EQ(omega[k], r.omega[k]);
  }
  EXPECT_EQ(sy::h5_read(path, "/averaging/edge").size(), 2u);
  EXPECT_EQ(sy::h5_read(path, "/averaging/F_sy").size(), 10u * 2u * 3u);
  EXPECT_EQ(sy::h5_read(path, "/averaging/steady").size(), 10u);
  EXPECT_EQ(sy::h5_read(path, "/summary/omega_mean").size(), 2u);
  EXPECT_EQ(sy::h5_read(path, "/summary/delta_star"), (std::vector<double>{1.0, 2.0}));
  // The stored window means equal the means of the stored per-step force over the window's steps.
  const auto big = sy::h5_read(path, "/force/big");
  const auto fdem = sy::h5_read(path, "/averaging/F_dem");
  const auto edge = sy::h5_read(path, "/averaging/edge");
  for (std::size_t w = 0; w < 10; ++w) {
    double fz = 0.0;
    for (std::size_t s = w * 1000; s < (w + 1) * 1000; ++s) fz += big[3 * s + 2];
    fz /= 1000.0;
    for (std::size_t j = 0; j < 2; ++j) {
      const double V = edge[j] * edge[j] * edge[j];
      EXPECT_NEAR(fdem[(w * 2 + j) * 3 + 2], fz / V, 1e-12 * std::abs(fz / V));
    }
  }
  fs::remove(path);
}

TEST(RunFile, RecomputeFromSamplesReproducesTheOnTheFlyResult) {
  const std::string path = temp_path("recompute.h5");
  const av::Results r = sy::write_run_file(path);
  const av::RecomputeReport rep = av::recompute_from_run_file(path, {});
  EXPECT_EQ(rep.source, "cv_samples");
  ASSERT_EQ(rep.results.omega.size(), r.omega.size());
  for (std::size_t k = 0; k < r.omega.size(); ++k) {
    if (std::isnan(r.omega[k])) continue;
    EXPECT_NEAR(rep.results.omega[k], r.omega[k], 1e-12 * r.omega[k]);
  }
  EXPECT_EQ(rep.results.steady, r.steady);
  EXPECT_FALSE(fs::exists(path + ".averaging-tmp"));
  // Other windows: 2 ms gives 5 windows, written in place.
  av::RecomputeOptions o;
  o.window_s = 2e-3;
  const av::RecomputeReport rep2 = av::recompute_from_run_file(path, o);
  EXPECT_EQ(rep2.results.windows, 5u);
  EXPECT_EQ(sy::h5_read(path, "/averaging/omega").size(), 10u);
  // Thinned samples (every 200 steps) leave this stationary field unchanged.
  o = {};
  o.sample_every = 200;
  const av::RecomputeReport rep3 = av::recompute_from_run_file(path, o);
  EXPECT_EQ(rep3.results.samples[3], 5u);
  o.sample_every = 150;
  EXPECT_THROW((void)av::recompute_from_run_file(path, o), ssdrag::InvalidArgument);
  fs::remove(path);
}

namespace {

/// The message of the InvalidArgument recompute_from_run_file throws, or "(none)".
std::string refusal(const std::string& path, const av::RecomputeOptions& o) {
  try {
    (void)av::recompute_from_run_file(path, o);
  } catch (const ssdrag::InvalidArgument& e) {
    return e.what();
  }
  return "(none)";
}

}  // namespace

// Called from code, the refusals name the options as RecomputeOptions' members, not as ssdrag-dem average's flags
// (a caller in code has no --window to give); with named_as_flags, as the flags. Samples can only be thinned:
// sample_every is said to be a multiple of the stored interval in the allowed range.
TEST(RunFile, RecomputeRefusalsNameTheOptionsAsTheCallerGaveThem) {
  const std::string path = temp_path("names.h5");
  (void)sy::write_run_file(path);
  av::RecomputeOptions o;
  o.window_s = 1.0;
  const std::string too_long = refusal(path, o);
  EXPECT_EQ(too_long, "averaging: RecomputeOptions::window_s = 1 s (1000000 steps) is longer than the run in " + path +
                          " (10000 steps = 0.01 s): no window would be complete; choose RecomputeOptions::window_s in "
                          "(0, 0.01] s");
  o.named_as_flags = true;
  EXPECT_EQ(refusal(path, o), "averaging: --window = 1 s (1000000 steps) is longer than the run in " + path +
                                  " (10000 steps = 0.01 s): no window would be complete; choose --window in (0, 0.01] s");
  o = {};
  o.sample_every = 150;
  EXPECT_EQ(refusal(path, o), "averaging: RecomputeOptions::sample_every = 150 steps is not a multiple of the stored "
                              "interval 100 steps of /cv_samples: allowed range [1, 1000] steps, a multiple of the "
                              "stored interval 100");
  o.sample_every = 2000;
  EXPECT_EQ(refusal(path, o), "averaging: RecomputeOptions::sample_every = 2000 steps is larger than one window (the "
                              "run's averaging.window = 0.001 s = 1000 steps): windows would hold no CV sample (omega "
                              "NaN); allowed range [1, 1000] steps, a multiple of the stored interval 100");
  o = {};
  o.window_s = 5e-5;  // 50 steps: shorter than the stored interval
  EXPECT_EQ(refusal(path, o), "averaging: the run's averaging.sample_every = 100 steps is larger than one window "
                              "(RecomputeOptions::window_s = 5e-05 s = 50 steps): windows would hold no CV sample "
                              "(omega NaN); no multiple of the stored interval 100 steps fits in one window (50 "
                              "steps): choose RecomputeOptions::window_s >= 100 steps (0.0001 s), or "
                              "RecomputeOptions::source = SampleSource::snapshots");
  o = {};
  o.edges = std::vector<double>{0.5, 1.0};
  EXPECT_NE(refusal(path, o).find("averaging: RecomputeOptions::edges = [0.5, 1]: the smallest edge 0.5"),
            std::string::npos) << refusal(path, o);
  o.edges = std::vector<double>{1.0, -2.0};
  EXPECT_EQ(refusal(path, o), "averaging: RecomputeOptions::edges = [1, -2]: the edge -2 is outside the allowed range "
                              "(0, inf) (units of d_s + d_b)");
  fs::remove(path);
}

TEST(RunFile, RecomputeFromSnapshotsWithOtherEdgesToAnotherFile) {
  const std::string path = temp_path("snap.h5");
  const std::string out = temp_path("snap-out.h5");
  const av::Results r = sy::write_run_file(path, {4500, 5500});
  av::RecomputeOptions o;
  o.edges = std::vector<double>{1.0, 1.5};
  o.output = out;
  const av::RecomputeReport rep = av::recompute_from_run_file(path, o);
  EXPECT_EQ(rep.source, "snapshots");
  EXPECT_EQ(rep.samples, 2u);
  EXPECT_FALSE(rep.notes.empty());  // few snapshots for 10 windows
  // The automatic choice says why it took the snapshots: the edges asked for are not those of /cv_samples.
  const bool says_why = std::any_of(rep.notes.begin(), rep.notes.end(), [](const std::string& n) {
    return n.find("the CV edges asked for (1, 1.5) differ from those of /cv_samples (") != std::string::npos &&
           n.find("the CV fields come from the 2 snapshots instead") != std::string::npos;
  });
  EXPECT_TRUE(says_why) << (rep.notes.empty() ? std::string() : rep.notes.front());
  EXPECT_NEAR(rep.results.alpha_s[4 * 2 + 0], r.alpha_s[4 * 2 + 0], 1e-15);
  EXPECT_NEAR(rep.results.omega[5 * 2 + 0], r.omega[5 * 2 + 0], 1e-12 * r.omega[5 * 2 + 0]);
  EXPECT_TRUE(std::isnan(rep.results.alpha_s[3 * 2]));  // no snapshot in window 3
  EXPECT_EQ(sy::h5_read(path, "/averaging/edge").size(), 2u);
  EXPECT_NEAR(sy::h5_read(out, "/averaging/edge_rel")[1], 1.5, 1e-15);
  // Asking for samples of edges that were not sampled fails and leaves both files as they were.
  o.source = av::SampleSource::samples;
  EXPECT_THROW((void)av::recompute_from_run_file(path, o), ssdrag::dem::RunFileError);
  try {
    (void)av::recompute_from_run_file(path, o);
  } catch (const ssdrag::dem::RunFileError& e) {  // names the stored edges and the ones asked for
    const std::string m = e.what();
    EXPECT_NE(m.find("/cv_samples holds the CV edges "), std::string::npos) << m;
    EXPECT_NE(m.find("not the 1, 1.5 asked for: give RecomputeOptions::edges = ["), std::string::npos) << m;
  }
  EXPECT_FALSE(fs::exists(out + ".averaging-tmp"));
  fs::remove(path);
  fs::remove(out);
}

// The refusals of read_raw_series (samples asked for, not stored for these edges or at all) and the fallback
// to snapshots that give no omega name the options as the caller gave them: read_raw_series' own parameters
// (edges_m in metres) by default, RecomputeOptions' members (units of d_s + d_b) as recompute_from_run_file
// asks, ssdrag-dem average's flags with named_as_flags.
TEST(RunFile, SampleSourceRefusalsNameTheOptionsAsTheCallerGaveThem) {
  const std::string path = temp_path("source-names.h5");
  (void)sy::write_run_file(path, {4500});  // one snapshot: no two windows with a sample, no steady omega
  av::Config cfg = av::config_from_run_file(path);
  cfg.options.edges = {1.0, 1.5};
  const auto raw_refusal = [&](std::optional<av::OptionNaming> naming) {
    std::string used;
    try {
      if (naming) {
        (void)av::read_raw_series(path, cfg, cfg.edges_m(), av::SampleSource::samples, used, *naming);
      } else {
        (void)av::read_raw_series(path, cfg, cfg.edges_m(), av::SampleSource::samples, used);
      }
    } catch (const ssdrag::dem::RunFileError& e) {
      return std::string(e.what());
    }
    return std::string("(none)");
  };
  const std::string holds = path + ": /cv_samples holds the CV edges 1, 2 (x (d_s + d_b)), not the 1, 1.5 asked for: ";
  EXPECT_EQ(raw_refusal(std::nullopt), holds + "give edges_m = [0.003, 0.006] m for the CV samples, or "
                                               "source = SampleSource::snapshots");
  EXPECT_EQ(raw_refusal(av::OptionNaming::read_raw_series_parameters), raw_refusal(std::nullopt));
  EXPECT_EQ(raw_refusal(av::OptionNaming::recompute_options),
            holds + "give RecomputeOptions::edges = [1, 2] for the CV samples, or "
                    "RecomputeOptions::source = SampleSource::snapshots");
  EXPECT_EQ(raw_refusal(av::OptionNaming::flags),
            holds + "give --edges 1,2 for the CV samples, or --source snapshots");
  // Through recompute_from_run_file, as its options or its flags.
  av::RecomputeOptions so;
  so.edges = std::vector<double>{1.0, 1.5};
  so.source = av::SampleSource::samples;
  const auto recompute_refusal = [&] {
    try {
      (void)av::recompute_from_run_file(path, so);
    } catch (const ssdrag::dem::RunFileError& e) {
      return std::string(e.what());
    }
    return std::string("(none)");
  };
  EXPECT_EQ(recompute_refusal(), raw_refusal(av::OptionNaming::recompute_options));
  so.named_as_flags = true;
  EXPECT_EQ(recompute_refusal(), raw_refusal(av::OptionNaming::flags));
  // The automatic source falls back to the one snapshot: refused (when asked to) with the edges that would do.
  av::RecomputeOptions o;
  o.edges = std::vector<double>{1.0, 1.5};
  o.refuse_fallback_without_omega = true;
  o.output = temp_path("source-names-out.h5");
  const std::string head = "averaging: the CV edges asked for (1, 1.5) are not those of /cv_samples (1, 2), and the "
                           "1 snapshots of " + path + " give no CV a finite omega (steady mean) either: 1 of 10 "
                           "windows hold a snapshot, the steady mean needs at least 2 steady windows with a finite "
                           "omega; give ";
  EXPECT_EQ(refusal(path, o), head + "RecomputeOptions::edges = [1, 2] to use /cv_samples (RecomputeOptions::source = "
                                     "SampleSource::snapshots gives the per-window values)");
  o.named_as_flags = true;
  EXPECT_EQ(refusal(path, o), head + "--edges 1,2 to use /cv_samples (--source snapshots gives the per-window values)");
  EXPECT_FALSE(fs::exists(o.output));
  // Without /cv_samples at all.
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  EXPECT_GE(H5Ldelete(f, "/cv_samples", H5P_DEFAULT), 0);
  H5Fclose(f);
  const std::string none = path + ": no /cv_samples (the run was not averaged on the fly): use ";
  EXPECT_EQ(raw_refusal(std::nullopt), none + "source = SampleSource::snapshots");
  EXPECT_EQ(raw_refusal(av::OptionNaming::recompute_options), none + "RecomputeOptions::source = SampleSource::snapshots");
  EXPECT_EQ(raw_refusal(av::OptionNaming::flags), none + "--source snapshots");
  fs::remove(path);
}

namespace {

/// The numbers of a hint's edge list: "... give edges_m = [a, b] m ...", "[a, b]" or "--edges a,b".
std::vector<double> hinted_edges(const std::string& message, const std::string& after) {
  std::size_t at = message.find(after);
  if (at == std::string::npos) return {};
  at += after.size();
  const std::size_t end = message.find(after.back() == '[' ? ']' : ' ', at);
  std::vector<double> v;
  const std::string list = message.substr(at, end - at);
  const char* p = list.c_str();
  while (*p != '\0') {
    char* next = nullptr;
    v.push_back(std::strtod(p, &next));
    if (next == p) return {};
    p = next;
    while (*p == ',' || *p == ' ') ++p;
  }
  return v;
}

}  // namespace

// Stored edges of more than 6 significant digits: the hint of each naming gives them so that following it
// works (it gave them as %.6g, "1, 2", which same_edges, to 1e-9, refused again).
TEST(RunFile, FollowingTheEdgesHintOfARefusalWorksForEdgesOfManyDigits) {
  const std::string path = temp_path("many-digits.h5");
  (void)sy::write_run_file(path);
  const double unit = sy::d_s + sy::d_b;
  const std::vector<double> stored = {1.0000001234567 * unit, 2.0000002345678 * unit};
  {
    const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(f, 0);
    const hid_t ds = H5Dopen2(f, "/cv_samples/edge", H5P_DEFAULT);
    ASSERT_GE(ds, 0);
    EXPECT_GE(H5Dwrite(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, stored.data()), 0);
    H5Dclose(ds);
    H5Fclose(f);
  }
  const av::Config cfg = av::config_from_run_file(path);  // edges 1, 2: not the stored ones to 1e-9
  const auto raw_message = [&](const std::vector<double>& edges_m, av::OptionNaming naming) {
    std::string used;
    try {
      (void)av::read_raw_series(path, cfg, edges_m, av::SampleSource::samples, used, naming);
    } catch (const ssdrag::dem::RunFileError& e) {
      return std::string(e.what());
    }
    return "(none) " + used;
  };
  // read_raw_series' own parameters: the stored edges in metres.
  const std::string m = raw_message(cfg.edges_m(), av::OptionNaming::read_raw_series_parameters);
  const std::vector<double> metres = hinted_edges(m, "give edges_m = [");
  ASSERT_EQ(metres.size(), 2u) << m;
  EXPECT_EQ(raw_message(metres, av::OptionNaming::read_raw_series_parameters), "(none) cv_samples");
  // RecomputeOptions::edges and --edges: units of d_s + d_b, followed through recompute_from_run_file.
  for (const av::OptionNaming naming : {av::OptionNaming::recompute_options, av::OptionNaming::flags}) {
    const bool flags = naming == av::OptionNaming::flags;
    const std::string r = raw_message(cfg.edges_m(), naming);
    const std::vector<double> relative = hinted_edges(r, flags ? "give --edges " : "give RecomputeOptions::edges = [");
    ASSERT_EQ(relative.size(), 2u) << r;
    EXPECT_NE(r.find(flags ? "--edges 1.0000001234567,2.0000002345678 " : "edges = [1.0000001234567, 2.0000002345678]"),
              std::string::npos) << r;  // the fewest digits that give the stored edges back
    av::RecomputeOptions o;
    o.edges = relative;
    o.source = av::SampleSource::samples;
    o.named_as_flags = flags;
    o.output = temp_path("many-digits-out.h5");
    const av::RecomputeReport rep = av::recompute_from_run_file(path, o);  // no refusal
    EXPECT_EQ(rep.source, "cv_samples");
    fs::remove(o.output);
  }
  fs::remove(path);
}

TEST(RunFile, MissingFileIsAnError) {
  EXPECT_THROW((void)av::recompute_from_run_file(temp_path("does-not-exist.h5"), {}), ssdrag::dem::RunFileError);
}

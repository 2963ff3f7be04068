// The C++ transform and cascade against PyWavelets: golden vectors written by
// tests/denoise/pywt_golden.py into the build tree (ctest fixture denoise_golden), 1e-12 absolute.
#include <gtest/gtest.h>

#include "denoise_measures.hpp"
#include "tadds/denoise/cascade.hpp"
#include "tadds/denoise/dwt.hpp"
#include "tadds/denoise/wavelet.hpp"

using namespace tadds::denoise;
using namespace tadds::test;

namespace {

constexpr double kTol = 1e-12;

const Golden& golden() {
  static const Golden g = load_golden(TADDS_BINARY_DIR "/tests/denoise/pywt_golden.txt");
  return g;
}

#define REQUIRE_GOLDEN()                                 \
  const Golden& g = golden();                            \
  ASSERT_TRUE(g.error.empty()) << g.error;               \
  ASSERT_EQ(g.records, g.end_count) << "truncated file"; \
  RecordProperty("reference", g.header)

}  // namespace

TEST(PywtGolden, FileIsCompleteAndCoversTheMatrix) {
  REQUIRE_GOLDEN();
  EXPECT_EQ(g.filters.size(), 40u);
  EXPECT_GE(g.wavedec.size(), 400u);
  EXPECT_EQ(g.cascade.size(), 64u);
}

TEST(PywtGolden, FiltersAreTheSameDoubles) {
  REQUIRE_GOLDEN();
  for (int n = 1; n <= 10; ++n) {
    const Wavelet& w = daubechies(n);
    const std::string name = "db" + std::to_string(n);
    EXPECT_EQ(w.dec_lo, g.filters.at(name + " dec_lo")) << name;
    EXPECT_EQ(w.dec_hi, g.filters.at(name + " dec_hi")) << name;
    EXPECT_EQ(w.rec_lo, g.filters.at(name + " rec_lo")) << name;
    EXPECT_EQ(w.rec_hi, g.filters.at(name + " rec_hi")) << name;
  }
}

TEST(PywtGolden, WavedecAndWaverecMatch) {
  REQUIRE_GOLDEN();
  for (const WavedecCase& c : g.wavedec) {
    const WavedecCheck r = check_wavedec(g, c);
    ASSERT_EQ(r.band_sizes.size(), c.bands.size()) << r.what;
    for (std::size_t i = 0; i < r.band_sizes.size(); ++i) {
      ASSERT_EQ(r.band_sizes[i], c.bands[i].size()) << r.what << " band " << i;
      EXPECT_LE(r.band_errors[i], kTol) << r.what << " band " << i;
    }
    ASSERT_EQ(r.rec_size, c.rec.size()) << r.what;  // waverec of PyWavelets' own coefficients
    EXPECT_LE(r.rec_error, kTol) << r.what;
  }
}

TEST(PywtGolden, CascadeMatches) {
  REQUIRE_GOLDEN();
  for (const CascadeCase& c : g.cascade) {
    const CascadeCheck r = check_cascade(g, c);  // pass by pass, and the public one-call form
    ASSERT_EQ(r.y.size(), c.y.size()) << r.what;
    EXPECT_NEAR(r.sigma, c.sigma, kTol) << r.what;
    EXPECT_NEAR(r.threshold, c.t, kTol) << r.what;
    EXPECT_LE(r.error, kTol) << r.what;
    EXPECT_EQ(r.y_one_call, r.y) << r.what;
  }
}

TEST(PywtGolden, CascadeCasesExerciseTheThreshold) {
  // A golden cascade in which stage 2 changes nothing would not test it: check it bites.
  REQUIRE_GOLDEN();
  const Wavelet& w = daubechies(8);
  int biting = 0;
  for (const CascadeCase& c : g.cascade) {
    if (c.d == 0 || c.reading != "overlap-band") continue;
    ChannelCascade stage1;
    stage1.level = c.level;
    stage1.threshold_levels = 0;
    const std::vector<double> y1 = cascade_denoise(g.signals.at(c.signal), w, stage1, boundary_from_string(c.mode));
    if (max_abs_diff(y1, c.y) > 1e-3) ++biting;
  }
  EXPECT_GE(biting, 20);
}

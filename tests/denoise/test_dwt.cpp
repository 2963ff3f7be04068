// Daubechies filter identities, perfect reconstruction, and the transform's input checks.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "denoise_measures.hpp"
#include "tadds/core/error.hpp"
#include "tadds/denoise/dwt.hpp"
#include "tadds/denoise/wavelet.hpp"
#include "test_util.hpp"

using namespace tadds;
using namespace tadds::denoise;

namespace {

using tadds::test::error_of;
using tadds::test::random_signal;

}  // namespace

TEST(Daubechies, DefiningIdentities) {
  for (int n = 1; n <= 10; ++n) {
    const Wavelet& w = daubechies(n);
    const std::size_t f = w.length();
    ASSERT_EQ(f, static_cast<std::size_t>(2 * n));
    EXPECT_EQ(w.name, "db" + std::to_string(n));
    const std::vector<double>& h = w.rec_lo;
    double sum = 0.0;
    for (double v : h) sum += v;
    EXPECT_NEAR(sum, std::sqrt(2.0), 1e-14) << w.name;
    // Orthonormal to its even shifts.
    for (std::size_t m = 0; 2 * m < f; ++m) {
      double s = 0.0;
      for (std::size_t k = 0; k + 2 * m < f; ++k) s += h[k] * h[k + 2 * m];
      EXPECT_NEAR(s, m == 0 ? 1.0 : 0.0, 1e-14) << w.name << " shift " << 2 * m;
    }
    // Quadrature mirror relations (PyWavelets' conventions).
    for (std::size_t k = 0; k < f; ++k) {
      const double sign = k % 2 == 0 ? 1.0 : -1.0;
      EXPECT_EQ(w.dec_lo[k], h[f - 1 - k]);
      EXPECT_EQ(w.rec_hi[k], sign * h[f - 1 - k]);
      EXPECT_EQ(w.dec_hi[k], -sign * h[k]);
      EXPECT_EQ(w.rec_hi[k], w.dec_hi[f - 1 - k]);
    }
    // The high-pass is orthogonal to the low-pass at every even shift.
    for (std::size_t m = 0; 2 * m < f; ++m) {
      double s1 = 0.0, s2 = 0.0;
      for (std::size_t k = 0; k + 2 * m < f; ++k) {
        s1 += h[k] * w.rec_hi[k + 2 * m];
        s2 += w.rec_hi[k] * h[k + 2 * m];
      }
      EXPECT_NEAR(s1, 0.0, 1e-14);
      EXPECT_NEAR(s2, 0.0, 1e-14);
    }
    // Exactly N vanishing moments: sum_k k^p g[k] = 0 for p < N, and not for p = N (moments about
    // the filter's centre, which keeps the cancellation in the sums small).
    const double centre = 0.5 * static_cast<double>(f - 1);
    for (int p = 0; p <= n; ++p) {
      double s = 0.0, scale = 0.0;
      for (std::size_t k = 0; k < f; ++k) {
        const double t = std::pow(static_cast<double>(k) - centre, p) * w.rec_hi[k];
        s += t;
        scale += std::abs(t);
      }
      if (p < n) {
        EXPECT_LT(std::abs(s) / scale, 1e-12) << w.name << " moment " << p;
      } else {
        EXPECT_GT(std::abs(s) / scale, 1e-4) << w.name << " moment " << p;
      }
    }
  }
}

TEST(Daubechies, Names) {
  EXPECT_EQ(&wavelet_by_name("db8"), &daubechies(8));
  EXPECT_EQ(&wavelet_by_name("haar"), &daubechies(1));
  EXPECT_EQ(&wavelet_by_name("db10"), &daubechies(10));
  for (const char* bad : {"db0", "db11", "db08", "sym8", "db", "DB8", "db8x"})
    EXPECT_NE(error_of([&] { wavelet_by_name(bad); }).find("unknown wavelet"), std::string::npos) << bad;
  EXPECT_NE(error_of([] { daubechies(0); }).find("db1 ... db10"), std::string::npos);
}

TEST(Dwt, MaxLevelIsPyWavelets) {
  EXPECT_EQ(dwt_max_level(1000, 16), 6);  // floor(log2(1000 / 15)) = floor(6.06)
  EXPECT_EQ(dwt_max_level(960, 16), 6);   // 15 * 64 exactly
  EXPECT_EQ(dwt_max_level(959, 16), 5);
  EXPECT_EQ(dwt_max_level(14, 16), 0);
  EXPECT_EQ(dwt_max_level(1024, 2), 10);
  EXPECT_EQ(dwt_coeff_len(37, 16, Boundary::kSymmetric), 26u);
  EXPECT_EQ(dwt_coeff_len(37, 16, Boundary::kPeriodization), 19u);
}

TEST(Dwt, PerfectReconstruction) {
  for (const tadds::test::Reconstruction& r : tadds::test::perfect_reconstruction()) {
    ASSERT_GE(r.out_size, r.n) << r.what;
    ASSERT_LE(r.out_size, r.n + 1) << r.what;  // odd lengths come back one longer, as in PyWavelets
    ASSERT_LE(r.max_error, 1e-12) << r.what;   // every sample (a NaN fails too)
  }
}

TEST(Dwt, PeriodizationIsOrthogonal) {
  const Wavelet& w = daubechies(8);
  const auto x = random_signal(2048, 5);
  double ex = 0.0, ec = 0.0;
  for (double v : x) ex += v * v;
  for (const auto& band : wavedec(x, w, 5, Boundary::kPeriodization))
    for (double v : band) ec += v * v;
  EXPECT_NEAR(ec / ex, 1.0, 1e-13);
}

TEST(Dwt, BadInput) {
  const Wavelet& w = daubechies(8);
  std::vector<double> x(100, 1.0);
  EXPECT_NE(error_of([&] { wavedec(std::vector<double>{}, w, 1, Boundary::kSymmetric); }).find("empty"),
            std::string::npos);
  EXPECT_NE(error_of([&] { wavedec(x, w, -1, Boundary::kSymmetric); }).find("negative"), std::string::npos);
  x[42] = std::nan("");
  EXPECT_NE(error_of([&] { wavedec(x, w, 2, Boundary::kSymmetric); }).find("sample 42 is not finite"),
            std::string::npos);
  x[42] = -INFINITY;
  EXPECT_NE(error_of([&] { wavedec(x, w, 2, Boundary::kSymmetric); }).find("sample 42 is not finite"),
            std::string::npos);
  std::vector<double> out;
  EXPECT_NE(error_of([&] {
              idwt({1.0, 2.0}, {1.0}, w, Boundary::kSymmetric, out);
            }).find("lengths differ"),
            std::string::npos);
  EXPECT_NE(error_of([&] {
              waverec({{1.0, 2.0, 3.0}, {1.0}}, w, Boundary::kPeriodization);
            }).find("does not fit"),
            std::string::npos);
  EXPECT_NE(error_of([] { boundary_from_string("zero"); }).find("symmetric, periodization"), std::string::npos);
}

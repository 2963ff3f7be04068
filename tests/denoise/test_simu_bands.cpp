// Vibration-band and motion-band figures of the streaming denoiser, on the flight/sensor
// simulator's SIMU data (OnTheSimulatorsSimuData) and on SIMU-like synthetic data with probe tones
// (synthetic_simu() below: tones at chosen frequencies give the gain per frequency).
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <random>
#include <unsupported/Eigen/FFT>

#include "tadds/denoise/streaming.hpp"
#include "tadds/sim/simulate.hpp"
#include "test_signals.hpp"

using namespace tadds;
using namespace tadds::denoise;
using core::ImuIncrement;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kG = 9.80665;

struct Tone {
  double f_hz;
  double amp;  ///< rate amplitude: rad/s (gyros) or m/s^2 (accelerometers)
};

/// A SIMU record and the motion it measures.
struct SimuRecord {
  double fs_hz = 200.0;
  std::vector<ImuIncrement> measured;  ///< motion + vibration + sensor noise
  std::vector<ImuIncrement> motion;    ///< motion only (the truth the denoiser should keep)
  std::vector<Tone> gyro_tones, accel_tones;
};

/// Exact increment of A sin(2 pi f t + ph) over [t - dt, t].
double tone_increment(const Tone& k, double ph, double t, double dt) {
  const double w = 2 * kPi * k.f_hz;
  return k.amp / w * (std::cos(w * (t - dt) + ph) - std::cos(w * t + ph));
}

/// SIMU-like data at fs_hz (2^15 samples, 164 s at 200 Hz), per axis:
///  motion   gyros 0.1, 0.5, 1.5, 3 Hz (0.05, 0.02, 0.01, 0.003 rad/s); accelerometers 1 g on z plus
///           0.05, 0.3, 1, 1.5 Hz (1.0, 0.5, 0.3, 0.1 m/s^2): manoeuvres and turbulence response.
///           The paper's motion bands reach 10 Hz (gyros) and 5 Hz (accelerometers, Table 2); these
///           tones stay where the default cascade keeps amplitude within 1% (MotionBandGainSweep
///           measures the whole band, docs/denoise.md has the figures);
///  noise    white, the paper's Table 4: 1.8 deg/(h sqrt(Hz)) and 50 ug/sqrt(Hz);
///  vibration band-limited 20-90 Hz (60 random tones), 0.5 deg/s and 0.3 g rms per axis.
const std::vector<Tone> kGyroMotion = {{0.1, 0.05}, {0.5, 0.02}, {1.5, 0.01}, {3.0, 0.003}};
const std::vector<Tone> kAccelMotion = {{0.05, 1.0}, {0.3, 0.5}, {1.0, 0.3}, {1.5, 0.1}};

SimuRecord synthetic_simu(unsigned seed, const std::vector<Tone>& gyro_tones = kGyroMotion,
                          const std::vector<Tone>& accel_tones = kAccelMotion, std::size_t n = std::size_t{1} << 15,
                          double fs_hz = 200.0) {
  SimuRecord r;
  r.fs_hz = fs_hz;
  r.gyro_tones = gyro_tones;
  r.accel_tones = accel_tones;
  const double dt = 1.0 / fs_hz;
  const double gyro_noise = 1.8 * kPi / 180.0 / 3600.0 * std::sqrt(dt);  // rad per increment
  const double accel_noise = 50e-6 * kG * std::sqrt(dt);                 // m/s per increment
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  struct Vib {
    double f, ph;
  };
  std::vector<Vib> vib[6];
  std::vector<double> phase[6];
  for (int c = 0; c < 6; ++c) {
    for (int k = 0; k < 60; ++k) vib[c].push_back({20.0 + 70.0 * uni(rng), 2 * kPi * uni(rng)});
    for (std::size_t k = 0; k < 8; ++k) phase[c].push_back(2 * kPi * uni(rng));
  }
  const double vib_rms[2] = {0.5 * kPi / 180.0, 0.3 * kG};
  r.measured.resize(n);
  r.motion.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i + 1) * dt;
    ImuIncrement& m = r.motion[i];
    m.stamp_ns = static_cast<core::TimeNs>(i + 1) * 5'000'000;
    m.dt_s = dt;
    m.seq = i;
    ImuIncrement& s = r.measured[i];
    s = m;
    for (int c = 0; c < 6; ++c) {
      const bool gyro = c < 3;
      double motion = (c == 5) ? -kG * dt : 0.0;
      const auto& tones = gyro ? r.gyro_tones : r.accel_tones;
      for (std::size_t k = 0; k < tones.size(); ++k) motion += tone_increment(tones[k], phase[c][k], t, dt);
      double v = 0.0;
      for (const Vib& b : vib[c]) v += std::sin(2 * kPi * b.f * t + b.ph);
      v *= vib_rms[gyro ? 0 : 1] * std::sqrt(2.0 / 60.0) * dt;
      const double noise = (gyro ? gyro_noise : accel_noise) * gauss(rng);
      (gyro ? m.dtheta_b_rad[c] : m.dv_b_mps[c - 3]) = motion;
      (gyro ? s.dtheta_b_rad[c] : s.dv_b_mps[c - 3]) = motion + v + noise;
    }
  }
  return r;
}

std::vector<ImuIncrement> stream(const StreamingConfig& cfg, const std::vector<ImuIncrement>& in) {
  StreamingDenoiser d(cfg);
  std::vector<ImuIncrement> out;
  out.reserve(in.size());
  for (const auto& s : in) d.push(s, out);
  d.flush(out);
  return out;
}

/// Power of e in [f_lo, f_hi] Hz over samples [from, to) (Hann window; the same window for every
/// signal compared, so ratios are what matters).
double band_power(const std::vector<double>& e, double fs, double f_lo, double f_hi, std::size_t from, std::size_t to) {
  const std::size_t n = to - from;
  std::vector<double> x(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double hann = 0.5 - 0.5 * std::cos(2 * kPi * static_cast<double>(i) / static_cast<double>(n));
    x[i] = e[from + i] * hann;
  }
  Eigen::FFT<double> fft;
  std::vector<std::complex<double>> spec;
  fft.fwd(spec, x);
  double p = 0.0;
  for (std::size_t k = 0; k <= n / 2; ++k) {
    const double f = static_cast<double>(k) * fs / static_cast<double>(n);
    if (f >= f_lo && f <= f_hi) p += std::norm(spec[k]);
  }
  return p;
}

/// Joint least-squares amplitudes of the tones (and a constant) in y over [from, to).
std::vector<double> tone_amplitudes(const std::vector<double>& y, const std::vector<double>& f_hz, double fs,
                                    std::size_t from, std::size_t to) {
  const int m = static_cast<int>(2 * f_hz.size() + 1);
  Eigen::MatrixXd a(static_cast<Eigen::Index>(to - from), m);
  Eigen::VectorXd b(static_cast<Eigen::Index>(to - from));
  for (std::size_t i = from; i < to; ++i) {
    const auto r = static_cast<Eigen::Index>(i - from);
    for (std::size_t k = 0; k < f_hz.size(); ++k) {
      const double th = 2 * kPi * f_hz[k] * static_cast<double>(i) / fs;
      a(r, static_cast<Eigen::Index>(2 * k)) = std::cos(th);
      a(r, static_cast<Eigen::Index>(2 * k + 1)) = std::sin(th);
    }
    a(r, m - 1) = 1.0;
    b(r) = y[i];
  }
  const Eigen::VectorXd p = a.colPivHouseholderQr().solve(b);
  std::vector<double> amp(f_hz.size());
  for (std::size_t k = 0; k < f_hz.size(); ++k)
    amp[k] = std::hypot(p(static_cast<Eigen::Index>(2 * k)), p(static_cast<Eigen::Index>(2 * k + 1)));
  return amp;
}

}  // namespace

TEST(SimuBands, VibrationBandPowerFallsAndMotionTonesKeepTheirAmplitude) {
  const SimuRecord r = synthetic_simu(2009);
  const StreamingConfig cfg = StreamingConfig::for_rate(r.fs_hz);
  const auto out = stream(cfg, r.measured);
  ASSERT_EQ(out.size(), r.measured.size());
  const std::size_t from = 2000, to = out.size() - 2000;
  const std::vector<std::pair<double, double>> bands = {{0, 1}, {1, 3}, {3, 5}, {5, 10}, {10, 20}};
  for (int c = 0; c < 6; ++c) {
    const bool gyro = c < 3;
    const auto x = test::channel(r.measured, c), y = test::channel(out, c), m = test::channel(r.motion, c);
    std::vector<double> e_in(x.size()), e_out(x.size());
    for (std::size_t i = 0; i < x.size(); ++i) {
      e_in[i] = x[i] - m[i];  // vibration + sensor noise
      e_out[i] = y[i] - m[i];
    }
    const double factor =
        band_power(e_in, r.fs_hz, 20.0, 90.0, from, to) / band_power(e_out, r.fs_hz, 20.0, 90.0, from, to);
    std::vector<double> f;
    for (const Tone& k : gyro ? r.gyro_tones : r.accel_tones) f.push_back(k.f_hz);
    const auto a_true = tone_amplitudes(m, f, r.fs_hz, from, to);
    const auto a_out = tone_amplitudes(y, f, r.fs_hz, from, to);
    std::cout << "FIGURE SIMU-like " << (gyro ? "gyro" : "accel") << " axis " << c % 3
              << ": vibration-band (20-90 Hz) error power / " << factor << " (" << 10 * std::log10(factor)
              << " dB); error power out/in";
    for (const auto& b : bands)
      std::cout << " " << b.first << "-" << b.second << " Hz: "
                << band_power(e_out, r.fs_hz, b.first, b.second, from, to) /
                       band_power(e_in, r.fs_hz, b.first, b.second, from, to);
    std::cout << "; motion amplitude out/true";
    for (std::size_t k = 0; k < f.size(); ++k) {
      std::cout << " " << f[k] << " Hz: " << a_out[k] / a_true[k];
      EXPECT_NEAR(a_out[k] / a_true[k], 1.0, 0.01) << "channel " << c << " tone " << f[k] << " Hz";
    }
    std::cout << "\n";
    EXPECT_GT(factor, 1e6) << "channel " << c;  // measured: 1e8 (gyros), 2e10 (accelerometers)
  }
}

/// Hann-windowed spectrum of e over [from, to).
static std::vector<std::complex<double>> hann_spectrum(const std::vector<double>& e, std::size_t from, std::size_t to) {
  const std::size_t n = to - from;
  std::vector<double> x(n);
  for (std::size_t i = 0; i < n; ++i)
    x[i] = e[from + i] * (0.5 - 0.5 * std::cos(2 * kPi * static_cast<double>(i) / static_cast<double>(n)));
  Eigen::FFT<double> fft;
  std::vector<std::complex<double>> spec;
  fft.fwd(spec, x);
  return spec;
}

// The motion-band measurement on the simulator's data: the default scenario (C-manoeuvre, Table 4
// sensors, flexure, vibration modes at 8/20 Hz angular and 12/25 Hz linear) through the streaming
// denoiser at 200 Hz settings. Same scenario and seed with the vibration switched off gives the
// motion the SIMU measures (manoeuvre + flexure; the random streams are independent per process,
// so flexure, biases and noise are the same draws).
//  - motion gain per band = Re(sum Y conj(M)) / sum |M|^2 over the band's bins, DC excluded: the
//    gain the output applies to the motion (vibration and noise are uncorrelated with it);
//  - vibration: power of (output - motion) over (input - motion) in bands around the modes.
TEST(SimuBands, OnTheSimulatorsSimuData) {
  const sim::Scenario with_vib = sim::default_scenario();
  sim::Scenario no_vib = with_vib;
  for (auto& st : no_vib.simu) st.vibration = {};
  const std::uint64_t seed = 20261216;
  const sim::SimResult a = sim::simulate(with_vib, seed), b = sim::simulate(no_vib, seed);
  const auto& measured = a.simu[0].imu;
  const auto& motion = b.simu[0].imu_ideal;
  const auto out = stream(StreamingConfig::for_rate(200.0), measured);
  ASSERT_EQ(out.size(), measured.size());
  const double fs = 200.0;
  const std::size_t from = 1000, to = out.size() - 1000;  // away from the record ends (5 s)
  const std::size_t n = to - from;
  const std::vector<std::pair<double, double>> sub_gyro = {{0, 1}, {1, 3}, {3, 5}, {5, 10}},
                                               sub_accel = {{0, 1}, {1, 3}, {3, 5}};
  for (int c = 0; c < 6; ++c) {
    const bool gyro = c < 3;
    const double f_motion = gyro ? 10.0 : 5.0;  // the motion band of docs/denoise.md
    const auto x = test::channel(measured, c), y = test::channel(out, c), m = test::channel(motion, c);
    const auto X = hann_spectrum(x, from, to), Y = hann_spectrum(y, from, to), M = hann_spectrum(m, from, to);
    auto gain = [&](double lo, double hi, double* share = nullptr) {
      double num = 0.0, den = 0.0, all = 0.0;
      for (std::size_t k = 1; k <= n / 2; ++k) {
        const double f = static_cast<double>(k) * fs / static_cast<double>(n);
        if (f <= f_motion) all += std::norm(M[k]);
        if (f > lo && f <= hi) {
          num += (Y[k] * std::conj(M[k])).real();
          den += std::norm(M[k]);
        }
      }
      if (share) *share = den / all;
      return num / den;
    };
    auto err_power_ratio = [&](double lo, double hi) {
      double p_in = 0.0, p_out = 0.0;
      for (std::size_t k = 1; k <= n / 2; ++k) {
        const double f = static_cast<double>(k) * fs / static_cast<double>(n);
        if (f >= lo && f <= hi) {
          p_in += std::norm(X[k] - M[k]);
          p_out += std::norm(Y[k] - M[k]);
        }
      }
      return p_in / p_out;
    };
    const double g_band = gain(0.0, f_motion);
    std::cout << "FIGURE simulator " << (gyro ? "gyro" : "accel") << " axis " << c % 3 << ": motion gain 0-" << f_motion
              << " Hz " << g_band << " (";
    for (const auto& sb : gyro ? sub_gyro : sub_accel) {
      double share = 0.0;
      const double g = gain(sb.first, sb.second, &share);
      std::cout << sb.first << "-" << sb.second << " Hz: " << g << " at " << share << " of the motion power; ";
    }
    // Vibration: gyros see the 20 Hz angular mode above their band and the 8 Hz one inside it;
    // accelerometers see the 12 and 25 Hz linear modes (both above their 5 Hz band).
    const double vib_hi = gyro ? err_power_ratio(15.0, 30.0) : err_power_ratio(10.0, 30.0);
    std::cout << "); vibration error power reduced by " << vib_hi << " (" << 10 * std::log10(vib_hi) << " dB) in "
              << (gyro ? "15-30" : "10-30") << " Hz";
    if (gyro) {
      const double vib_8 = err_power_ratio(6.0, 10.0);
      std::cout << ", by " << vib_8 << " in 6-10 Hz (the 8 Hz mode, inside the gyro motion band)";
    }
    std::cout << "\n";
    // Measured (seed 20261216): whole band 0.9983-1.0001; 0-1 Hz within 5.3e-4; vibration reduced
    // 26-28x (gyros, 15-30 Hz) and 166-741x (accelerometers, 10-30 Hz). Above 1.5 Hz (accelerometers)
    // and 5 Hz (gyros) the gain falls (docs/denoise.md): that motion is < 0.7 % of the band's power.
    EXPECT_NEAR(g_band, 1.0, 0.01) << "channel " << c;
    EXPECT_NEAR(gain(0.0, 1.0), 1.0, 0.002) << "channel " << c;
    EXPECT_GT(vib_hi, gyro ? 10.0 : 50.0) << "channel " << c;
  }
}

// Gain of a single motion tone (0.01 rad/s, 0.5 m/s^2) over the motion band, on the same vibration and
// noise. The requirement "within 1% up to 5 Hz (accelerometers) / 10 Hz (gyros)" does not hold at the
// paper's levels: db8's transition band starts below the edge Fs/2^(L+1), and with vibration in the
// finest band the universal threshold removes band L+1 (see docs/denoise.md).
TEST(SimuBands, MotionBandGainSweep) {
  struct Config {
    const char* name;
    StreamingConfig cfg;
  };
  std::vector<Config> configs(4, {"", StreamingConfig::for_rate(200.0)});
  configs[0].name = "default (overlap-band, window sigma)";
  configs[1].name = "stage 1 only (d = 0)";
  configs[1].cfg.cascade.threshold_levels = 0;
  configs[2].name = "fixed sigma = Table 4 white noise";
  configs[2].cfg.cascade.sigma = SigmaSource::kFixed;
  configs[2].cfg.cascade.fixed_sigma_dtheta_rad = 1.8 * kPi / 180.0 / 3600.0 * std::sqrt(0.005);
  configs[2].cfg.cascade.fixed_sigma_dv_mps = 50e-6 * kG * std::sqrt(0.005);
  configs[3].name = "one level shallower, d = 0 (not the paper's)";
  configs[3].cfg.cascade.gyro_level = 2;
  configs[3].cfg.cascade.accel_level = 3;
  configs[3].cfg.cascade.threshold_levels = 0;
  // Highest probe frequency up to which docs/denoise.md says amplitude stays within 1% (gyro, accel).
  const double within_1pct[4][2] = {{3.0, 1.5}, {7.0, 3.5}, {5.0, 2.5}, {10.0, 5.0}};
  const std::vector<double> f_gyro = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10},
                            f_accel = {0.5, 1, 1.5, 2, 2.5, 3, 3.5, 4, 4.5, 5};
  const Wavelet& w = daubechies(8);
  const SimuRecord background = synthetic_simu(7, {}, {});  // vibration, noise and gravity only
  for (std::size_t ki = 0; ki < configs.size(); ++ki) {
    const Config& k = configs[ki];
    for (bool gyro : {true, false}) {
      // What the configuration does to the vibration (background only: error = output - gravity).
      {
        const int c = gyro ? 0 : 3;
        const auto x = test::channel(background.measured, c), m = test::channel(background.motion, c);
        const auto y = cascade_denoise(x, w, gyro ? k.cfg.cascade.gyro() : k.cfg.cascade.accel());
        std::vector<double> e_in(x.size()), e_out(x.size());
        for (std::size_t i = 0; i < x.size(); ++i) {
          e_in[i] = x[i] - m[i];
          e_out[i] = y[i] - m[i];
        }
        const double factor = band_power(e_in, 200.0, 20.0, 90.0, 2000, x.size() - 2000) /
                              band_power(e_out, 200.0, 20.0, 90.0, 2000, x.size() - 2000);
        std::cout << "FIGURE vibration-band (20-90 Hz) error power reduction, " << k.name << ", "
                  << (gyro ? "gyro" : "accel") << ": " << factor << " (" << 10 * std::log10(factor) << " dB)\n";
        // The shallower levels keep the motion band but let the 20-25 Hz vibration through (gyros).
        EXPECT_GT(factor, ki == 3 ? 10.0 : 1e6);
      }
      const auto& fs = gyro ? f_gyro : f_accel;
      std::cout << "FIGURE motion-band gain, " << k.name << ", " << (gyro ? "gyro" : "accel") << ":";
      for (double f : fs) {
        const Tone probe{f, gyro ? 0.01 : 0.5};
        const int c = gyro ? 0 : 3;
        std::vector<double> x = test::channel(background.measured, c), m = test::channel(background.motion, c);
        for (std::size_t i = 0; i < x.size(); ++i) {
          const double inc = tone_increment(probe, 0.3, static_cast<double>(i + 1) * 0.005, 0.005);
          x[i] += inc;
          m[i] += inc;
        }
        const auto y = cascade_denoise(x, w, gyro ? k.cfg.cascade.gyro() : k.cfg.cascade.accel());
        const double g = tone_amplitudes(y, {f}, 200.0, 2000, y.size() - 2000)[0] /
                         tone_amplitudes(m, {f}, 200.0, 2000, y.size() - 2000)[0];
        std::cout << " " << f << " Hz: " << g;
        if (f <= within_1pct[ki][gyro ? 0 : 1]) {
          EXPECT_NEAR(g, 1.0, 0.01) << k.name << " " << f << " Hz";
        }
      }
      std::cout << "\n";
    }
  }
}

// Accuracy against delay: the look-ahead option's output against the exact (full-delay) output.
TEST(SimuBands, LookaheadErrorAgainstDelay) {
  const SimuRecord r = synthetic_simu(11, kGyroMotion, kAccelMotion, 8192);
  const StreamingConfig exact_cfg = StreamingConfig::for_rate(r.fs_hz);
  const auto exact = stream(exact_cfg, r.measured);
  const std::size_t d_exact = StreamingDenoiser(exact_cfg).exact_delay_samples();
  double last_gyro = INFINITY, last_accel = INFINITY;
  for (std::size_t look : std::vector<std::size_t>{0, 50, 100, 150, 200, 250, 300, 350, 400, 464}) {
    StreamingConfig cfg = exact_cfg;
    cfg.lookahead_samples = look;
    const auto out = stream(cfg, r.measured);
    ASSERT_EQ(out.size(), exact.size());
    double max_gyro = 0.0, max_accel = 0.0, ss_gyro = 0.0, ss_accel = 0.0;
    std::size_t n = 0;
    for (std::size_t i = 1000; i + d_exact < out.size(); ++i, ++n) {
      const double g = (out[i].dtheta_b_rad - exact[i].dtheta_b_rad).cwiseAbs().maxCoeff() * r.fs_hz;  // rad/s
      const double a = (out[i].dv_b_mps - exact[i].dv_b_mps).cwiseAbs().maxCoeff() * r.fs_hz;          // m/s^2
      max_gyro = std::max(max_gyro, g);
      max_accel = std::max(max_accel, a);
      ss_gyro += (out[i].dtheta_b_rad - exact[i].dtheta_b_rad).squaredNorm() / 3 * r.fs_hz * r.fs_hz;
      ss_accel += (out[i].dv_b_mps - exact[i].dv_b_mps).squaredNorm() / 3 * r.fs_hz * r.fs_hz;
    }
    std::cout << "FIGURE look-ahead " << look << " samples (" << static_cast<double>(look) / r.fs_hz << " s): gyro max "
              << max_gyro << " rms " << std::sqrt(ss_gyro / static_cast<double>(n)) << " rad/s; accel max " << max_accel
              << " rms " << std::sqrt(ss_accel / static_cast<double>(n)) << " m/s^2 (against the exact " << d_exact
              << "-sample delay)\n";
    // Longer look-ahead, smaller error (up to rounding once it is negligible).
    EXPECT_LE(max_gyro, last_gyro + 1e-12);
    EXPECT_LE(max_accel, last_accel + 1e-12);
    last_gyro = max_gyro;
    last_accel = max_accel;
    if (look == 0) {
      EXPECT_GT(max_accel, 1e-3);  // a real trade-off, not a no-op
    }
  }
  EXPECT_LT(last_accel, 1e-9);
}

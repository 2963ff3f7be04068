// The measurements behind the denoise figures (see denoise_measures.hpp).
#include "denoise_measures.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <numeric>
#include <random>
#include <sstream>
#include <unsupported/Eigen/FFT>

#include "tadds/denoise/wavelet.hpp"
#include "tadds/sim/simulate.hpp"
#include "test_signals.hpp"

namespace tadds::test {

using core::ImuIncrement;
using namespace tadds::denoise;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kG = 9.80665;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::vector<double> read_values(std::istringstream& in, std::size_t n) {
  std::vector<double> v(n);
  for (auto& x : v) {
    std::string tok;
    in >> tok;
    x = std::strtod(tok.c_str(), nullptr);
  }
  return v;
}

/// Hann-windowed spectrum of e over [from, to).
std::vector<std::complex<double>> hann_spectrum(const std::vector<double>& e, std::size_t from, std::size_t to) {
  const std::size_t n = to - from;
  std::vector<double> x(n);
  for (std::size_t i = 0; i < n; ++i)
    x[i] = e[from + i] * (0.5 - 0.5 * std::cos(2 * kPi * static_cast<double>(i) / static_cast<double>(n)));
  Eigen::FFT<double> fft;
  std::vector<std::complex<double>> spec;
  fft.fwd(spec, x);
  return spec;
}

}  // namespace

double max_abs_diff(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return kNaN;
  double m = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double e = std::abs(a[i] - b[i]);
    if (!(e <= m)) m = e;  // keeps a NaN (std::max would drop it)
  }
  return m;
}

double rms(const std::vector<double>& a) {
  double s = 0.0;
  for (double v : a) s += v * v;
  return std::sqrt(s / static_cast<double>(a.size()));
}

// ---- PyWavelets golden vectors ------------------------------------------------------------------

Golden load_golden(const std::string& path) {
  Golden g;
  std::ifstream f(path);
  if (!f) {
    g.error = "golden file " + path +
              " is missing: the ctest fixture test denoise_golden_generate writes it, or "
              "/usr/bin/python3 tests/denoise/pywt_golden.py FILE (needs numpy and PyWavelets)";
    return g;
  }
  std::string line;
  while (std::getline(f, line)) {
    if (line.empty()) continue;
    if (line[0] == '#') {
      g.header = line;
      continue;
    }
    std::istringstream in(line);
    std::string kind;
    in >> kind;
    if (kind == "end") {
      in >> g.end_count;
      continue;
    }
    ++g.records;
    if (kind == "filter") {
      std::string name;
      std::size_t len = 0;
      in >> name >> len;
      for (const char* which : {"dec_lo", "dec_hi", "rec_lo", "rec_hi"})
        g.filters[name + " " + which] = read_values(in, len);
    } else if (kind == "signal") {
      std::string id;
      std::size_t n = 0;
      in >> id >> n;
      g.signals[id] = read_values(in, n);
    } else if (kind == "wavedec") {
      WavedecCase c;
      in >> c.wavelet >> c.mode >> c.level >> c.signal;
      for (int i = 0; i <= c.level; ++i) {
        std::size_t len = 0;
        in >> len;
        c.bands.push_back(read_values(in, len));
      }
      std::size_t len = 0;
      in >> len;
      c.rec = read_values(in, len);
      g.wavedec.push_back(std::move(c));
    } else if (kind == "cascade") {
      CascadeCase c;
      std::string wname;
      std::size_t n = 0;
      in >> wname >> c.mode >> c.level >> c.d >> c.thr >> c.reading >> c.signal >> c.sigma >> c.t >> n;
      c.y = read_values(in, n);
      g.cascade.push_back(std::move(c));
    } else {
      g.error = "unknown record '" + kind + "' in " + path;
      return g;
    }
    if (in.fail()) {
      g.error = "malformed record '" + kind + "' in " + path;
      return g;
    }
  }
  return g;
}

WavedecCheck check_wavedec(const Golden& g, const WavedecCase& c) {
  const std::vector<double>& x = g.signals.at(c.signal);
  WavedecCheck r;
  r.what = c.wavelet + " " + c.mode + " level " + std::to_string(c.level) + " n " + std::to_string(x.size());
  const Wavelet& w = wavelet_by_name(c.wavelet);
  const Boundary b = boundary_from_string(c.mode);
  const Coeffs got = wavedec(x, w, c.level, b);
  for (std::size_t i = 0; i < got.size(); ++i) {
    r.band_sizes.push_back(got[i].size());
    r.band_errors.push_back(i < c.bands.size() ? max_abs_diff(got[i], c.bands[i]) : kNaN);
  }
  const std::vector<double> rec = waverec(c.bands, w, b);  // from PyWavelets' own coefficients
  r.rec_size = rec.size();
  r.rec_error = max_abs_diff(rec, c.rec);
  return r;
}

CascadeCheck check_cascade(const Golden& g, const CascadeCase& c) {
  const Wavelet& w = daubechies(8);
  CascadeCheck r;
  r.what = c.mode + " L " + std::to_string(c.level) + " d " + std::to_string(c.d) + " " + c.thr + " " + c.reading;
  const std::vector<double>& x = g.signals.at(c.signal);
  ChannelCascade cc;
  cc.level = c.level;
  cc.threshold_levels = c.d;
  cc.threshold = threshold_mode_from_string(c.thr);
  cc.stage2 = stage2_reading_from_string(c.reading);
  cc.sigma = SigmaSource::kRecord;
  const Boundary b = boundary_from_string(c.mode);
  // Pass by pass (for sigma and T of the last pass), then the public one-call form.
  r.y = x;
  ShrinkReport rep;
  for (const ShrinkSpec& s : cc.passes()) r.y = wavelet_shrink(r.y.data(), r.y.size(), w, s, b, &rep);
  r.sigma = rep.sigma;
  r.threshold = rep.threshold;
  r.error = max_abs_diff(r.y, c.y);
  r.y_one_call = cascade_denoise(x, w, cc, b);
  return r;
}

// ---- transform ----------------------------------------------------------------------------------

std::vector<double> random_signal(std::size_t n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<double> x(n);
  double walk = 0.0;
  for (auto& v : x) {
    walk += 0.1 * g(rng);
    v = g(rng) + walk;
  }
  return x;
}

std::vector<Reconstruction> perfect_reconstruction() {
  std::vector<Reconstruction> out;
  for (int n = 1; n <= 10; ++n) {
    const Wavelet& w = daubechies(n);
    for (std::size_t len : {1u, 2u, 3u, 7u, 16u, 33u, 100u, 257u, 1024u}) {
      const auto x = random_signal(len, static_cast<unsigned>(len * 31 + static_cast<unsigned>(n)));
      for (Boundary b : {Boundary::kSymmetric, Boundary::kPeriodization}) {
        for (int level = 0; level <= dwt_max_level(len, w.length()) + 2; ++level) {
          const auto y = waverec(wavedec(x, w, level, b), w, b);
          Reconstruction r;
          r.what = w.name + " " + to_string(b) + " n " + std::to_string(len) + " level " + std::to_string(level);
          r.n = len;
          r.out_size = y.size();
          r.max_error = max_abs_diff(std::vector<double>(y.begin(), y.begin() + std::min(y.size(), len)), x);
          out.push_back(std::move(r));
        }
      }
    }
  }
  return out;
}

// ---- batch cascade ------------------------------------------------------------------------------

ChannelCascade stage1(int level) {
  ChannelCascade c;
  c.level = level;
  c.threshold_levels = 0;
  return c;
}

std::complex<double> tone_gain(const ChannelCascade& c, double f, std::size_t n) {
  const Wavelet& w = daubechies(8);
  std::complex<double> g = 0.0;
  for (double phase : {0.0, kPi / 2}) {
    std::vector<double> x(n);
    for (std::size_t i = 0; i < n; ++i) x[i] = std::cos(2 * kPi * f * static_cast<double>(i) + phase);
    const auto y = cascade_denoise(x, w, c);
    g += fit_tone(y, f, 2000, n - 2000) / std::polar(1.0, phase) / 2.0;
  }
  return g;
}

std::vector<Stage1Edge> stage1_edges() {
  std::vector<Stage1Edge> out;
  for (int level = 1; level <= 5; ++level) {
    Stage1Edge e;
    e.level = level;
    e.nominal = 1.0 / std::ldexp(1.0, level + 1);
    const ChannelCascade c = stage1(level);
    double lo = 0.7 * e.nominal, hi = 1.3 * e.nominal;
    e.gain_below = std::abs(tone_gain(c, lo));
    e.gain_above = std::abs(tone_gain(c, hi));
    for (int it = 0; it < 24; ++it) {
      const double mid = 0.5 * (lo + hi);
      (std::abs(tone_gain(c, mid)) > 0.5 ? lo : hi) = mid;
    }
    e.measured = 0.5 * (lo + hi);
    out.push_back(e);
  }
  return out;
}

RemovedIntegral removed_integral_5min() {
  const Wavelet& w = daubechies(8);
  const auto imu = imu_like(60000, 200.0, 22);
  const auto x = channel(imu, 5);
  const auto y = cascade_denoise(x, w, ChannelCascade{});
  RemovedIntegral r;
  double s = 0.0;
  std::size_t n1 = 0, n2 = 0;
  for (std::size_t i = 0; i < x.size() - 2000; ++i) {
    s += x[i] - y[i];
    if (i < 2000) continue;
    if (i < x.size() / 2) {
      r.max1 = std::max(r.max1, std::abs(s));
      r.mean1 += s;
      ++n1;
    } else {
      r.max2 = std::max(r.max2, std::abs(s));
      r.mean2 += s;
      ++n2;
    }
  }
  r.mean1 /= static_cast<double>(n1);
  r.mean2 /= static_cast<double>(n2);
  return r;
}

std::vector<Stage2Change> stage2_changes() {
  const Wavelet& w = daubechies(8);
  const auto imu = imu_like(4000, 200.0, 24);
  std::vector<Stage2Change> out;
  for (int ch : {0, 3}) {
    const auto x = channel(imu, ch);
    ChannelCascade c;
    c.level = ch < 3 ? 3 : 4;
    const auto y1 = cascade_denoise(x, w, stage1(c.level));
    c.stage2 = Stage2Reading::kPaperText;
    const auto y_paper = cascade_denoise(x, w, c);
    c.stage2 = Stage2Reading::kOverlapBand;
    const auto y_overlap = cascade_denoise(x, w, c);
    Stage2Change r;
    r.channel = ch;
    r.paper = max_abs_diff(y_paper, y1) / rms(y1);
    r.overlap = max_abs_diff(y_overlap, y1) / rms(y1);
    // The literal reading's sigma comes from stage 1's own d_1.
    ShrinkReport raw, literal;
    wavelet_shrink(x.data(), x.size(), w, c.passes()[0], Boundary::kSymmetric, &raw);
    c.stage2 = Stage2Reading::kPaperText;
    wavelet_shrink(y1.data(), y1.size(), w, c.passes()[1], Boundary::kSymmetric, &literal);
    r.raw_sigma = raw.sigma;
    r.literal_sigma = literal.sigma;
    out.push_back(r);
  }
  return out;
}

// ---- streaming ----------------------------------------------------------------------------------

std::vector<ImuIncrement> run_stream(StreamingDenoiser& d, const std::vector<ImuIncrement>& in, std::size_t chunk) {
  std::vector<ImuIncrement> all, out;
  for (std::size_t i = 0; i < in.size(); i += chunk) {
    for (std::size_t j = i; j < std::min(in.size(), i + chunk); ++j) d.push(in[j], out);
    all.insert(all.end(), out.begin(), out.end());
    out.clear();
  }
  d.flush(out);
  all.insert(all.end(), out.begin(), out.end());
  return all;
}

double max_diff(const std::vector<ImuIncrement>& a, const std::vector<ImuIncrement>& b, std::size_t from,
                std::size_t to) {
  double m = 0.0;
  for (std::size_t i = from; i < std::min({a.size(), b.size(), to}); ++i) {
    m = std::max(m, (a[i].dtheta_b_rad - b[i].dtheta_b_rad).cwiseAbs().maxCoeff());
    m = std::max(m, (a[i].dv_b_mps - b[i].dv_b_mps).cwiseAbs().maxCoeff());
  }
  return m;
}

CascadeConfig batch_of(const StreamingConfig& s) {
  CascadeConfig c = s.cascade;
  c.boundary = Boundary::kSymmetric;
  return c;
}

StreamVsBatch stream_vs_batch() {
  StreamVsBatch r;
  r.in = imu_like(6000, 200.0, 1);
  const StreamingConfig cfg = StreamingConfig::for_rate(200.0);
  const auto batch = cascade_denoise(r.in, batch_of(cfg));
  for (std::size_t chunk : std::vector<std::size_t>{1, 7, 1000}) {
    StreamingDenoiser d(cfg);
    StreamVsBatch::Run run;
    run.chunk = chunk;
    run.out = run_stream(d, r.in, chunk);
    run.max_diff = max_diff(run.out, batch);
    r.runs.push_back(std::move(run));
  }
  return r;
}

// ---- vibration and motion bands -----------------------------------------------------------------

const std::vector<Tone> kGyroMotion = {{0.1, 0.05}, {0.5, 0.02}, {1.5, 0.01}, {3.0, 0.003}};
const std::vector<Tone> kAccelMotion = {{0.05, 1.0}, {0.3, 0.5}, {1.0, 0.3}, {1.5, 0.1}};

double tone_increment(const Tone& k, double ph, double t, double dt) {
  const double w = 2 * kPi * k.f_hz;
  return k.amp / w * (std::cos(w * (t - dt) + ph) - std::cos(w * t + ph));
}

SimuRecord synthetic_simu(unsigned seed, const std::vector<Tone>& gyro_tones, const std::vector<Tone>& accel_tones,
                          std::size_t n, double fs_hz) {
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

double band_power(const std::vector<double>& e, double fs, double f_lo, double f_hi, std::size_t from, std::size_t to) {
  const std::size_t n = to - from;
  const auto spec = hann_spectrum(e, from, to);
  double p = 0.0;
  for (std::size_t k = 0; k <= n / 2; ++k) {
    const double f = static_cast<double>(k) * fs / static_cast<double>(n);
    if (f >= f_lo && f <= f_hi) p += std::norm(spec[k]);
  }
  return p;
}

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

SimuLikeBands simu_like_bands() {
  const SimuRecord r = synthetic_simu(2009);
  const auto out = stream(StreamingConfig::for_rate(r.fs_hz), r.measured);
  SimuLikeBands res;
  res.in_size = r.measured.size();
  res.out_size = out.size();
  if (res.out_size != res.in_size) return res;
  const std::size_t from = 2000, to = out.size() - 2000;
  for (int c = 0; c < 6; ++c) {
    const bool gyro = c < 3;
    const auto x = channel(r.measured, c), y = channel(out, c), m = channel(r.motion, c);
    std::vector<double> e_in(x.size()), e_out(x.size());
    for (std::size_t i = 0; i < x.size(); ++i) {
      e_in[i] = x[i] - m[i];  // vibration + sensor noise
      e_out[i] = y[i] - m[i];
    }
    SimuLikeChannel ch;
    ch.channel = c;
    ch.vib_factor = band_power(e_in, r.fs_hz, 20.0, 90.0, from, to) / band_power(e_out, r.fs_hz, 20.0, 90.0, from, to);
    ch.bands = {{0, 1}, {1, 3}, {3, 5}, {5, 10}, {10, 20}};
    for (const auto& b : ch.bands)
      ch.band_ratio.push_back(band_power(e_out, r.fs_hz, b.first, b.second, from, to) /
                              band_power(e_in, r.fs_hz, b.first, b.second, from, to));
    for (const Tone& k : gyro ? r.gyro_tones : r.accel_tones) ch.tone_hz.push_back(k.f_hz);
    const auto a_true = tone_amplitudes(m, ch.tone_hz, r.fs_hz, from, to);
    const auto a_out = tone_amplitudes(y, ch.tone_hz, r.fs_hz, from, to);
    for (std::size_t k = 0; k < ch.tone_hz.size(); ++k) ch.amp_ratio.push_back(a_out[k] / a_true[k]);
    res.channels.push_back(std::move(ch));
  }
  return res;
}

SimulatorBands simulator_bands() {
  // Same scenario and seed with the vibration switched off gives the motion the SIMU measures
  // (manoeuvre + flexure; the random streams are independent per process, so flexure, biases and
  // noise are the same draws).
  const sim::Scenario with_vib = sim::default_scenario();
  sim::Scenario no_vib = with_vib;
  for (auto& st : no_vib.simu) st.vibration = {};
  const std::uint64_t seed = 20261216;
  const sim::SimResult a = sim::simulate(with_vib, seed), b = sim::simulate(no_vib, seed);
  const auto& measured = a.simu[0].imu;
  const auto& motion = b.simu[0].imu_ideal;
  const auto out = stream(StreamingConfig::for_rate(200.0), measured);
  SimulatorBands res;
  res.in_size = measured.size();
  res.out_size = out.size();
  if (res.out_size != res.in_size) return res;
  const double fs = 200.0;
  const std::size_t from = 1000, to = out.size() - 1000;  // away from the record ends (5 s)
  const std::size_t n = to - from;
  const std::vector<std::pair<double, double>> sub_gyro = {{0, 1}, {1, 3}, {3, 5}, {5, 10}},
                                               sub_accel = {{0, 1}, {1, 3}, {3, 5}};
  for (int c = 0; c < 6; ++c) {
    const bool gyro = c < 3;
    SimulatorChannel ch;
    ch.channel = c;
    ch.f_motion = gyro ? 10.0 : 5.0;  // the motion band of docs/denoise.md
    const auto x = channel(measured, c), y = channel(out, c), m = channel(motion, c);
    const auto X = hann_spectrum(x, from, to), Y = hann_spectrum(y, from, to), M = hann_spectrum(m, from, to);
    auto gain = [&](double lo, double hi, double* share = nullptr) {
      double num = 0.0, den = 0.0, all = 0.0;
      for (std::size_t k = 1; k <= n / 2; ++k) {
        const double f = static_cast<double>(k) * fs / static_cast<double>(n);
        if (f <= ch.f_motion) all += std::norm(M[k]);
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
    ch.gain_band = gain(0.0, ch.f_motion);
    ch.gain_0_1 = gain(0.0, 1.0);
    for (const auto& sb : gyro ? sub_gyro : sub_accel) {
      SimulatorChannel::SubBand s;
      s.lo = sb.first;
      s.hi = sb.second;
      s.gain = gain(s.lo, s.hi, &s.share);
      ch.sub.push_back(s);
    }
    // Gyros see the 20 Hz angular mode above their band and the 8 Hz one inside it; accelerometers
    // see the 12 and 25 Hz linear modes (both above their 5 Hz band).
    ch.vib_lo = gyro ? 15.0 : 10.0;
    ch.vib_hi = 30.0;
    ch.vib = err_power_ratio(ch.vib_lo, ch.vib_hi);
    if (gyro) ch.vib_8 = err_power_ratio(6.0, 10.0);
    res.channels.push_back(std::move(ch));
  }
  return res;
}

std::vector<SweepResult> motion_band_sweep() {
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
  const std::vector<double> f_gyro = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10},
                            f_accel = {0.5, 1, 1.5, 2, 2.5, 3, 3.5, 4, 4.5, 5};
  const Wavelet& w = daubechies(8);
  const SimuRecord background = synthetic_simu(7, {}, {});  // vibration, noise and gravity only
  std::vector<SweepResult> out;
  for (std::size_t ki = 0; ki < configs.size(); ++ki) {
    const Config& k = configs[ki];
    for (bool gyro : {true, false}) {
      SweepResult r;
      r.config = ki;
      r.name = k.name;
      r.gyro = gyro;
      const int c = gyro ? 0 : 3;
      const ChannelCascade cascade = gyro ? k.cfg.cascade.gyro() : k.cfg.cascade.accel();
      // What the configuration does to the vibration (background only: error = output - gravity).
      {
        const auto x = channel(background.measured, c), m = channel(background.motion, c);
        const auto y = cascade_denoise(x, w, cascade);
        std::vector<double> e_in(x.size()), e_out(x.size());
        for (std::size_t i = 0; i < x.size(); ++i) {
          e_in[i] = x[i] - m[i];
          e_out[i] = y[i] - m[i];
        }
        r.vib_factor = band_power(e_in, 200.0, 20.0, 90.0, 2000, x.size() - 2000) /
                       band_power(e_out, 200.0, 20.0, 90.0, 2000, x.size() - 2000);
      }
      r.f_hz = gyro ? f_gyro : f_accel;
      for (double f : r.f_hz) {
        const Tone probe{f, gyro ? 0.01 : 0.5};
        std::vector<double> x = channel(background.measured, c), m = channel(background.motion, c);
        for (std::size_t i = 0; i < x.size(); ++i) {
          const double inc = tone_increment(probe, 0.3, static_cast<double>(i + 1) * 0.005, 0.005);
          x[i] += inc;
          m[i] += inc;
        }
        const auto y = cascade_denoise(x, w, cascade);
        r.gain.push_back(tone_amplitudes(y, {f}, 200.0, 2000, y.size() - 2000)[0] /
                         tone_amplitudes(m, {f}, 200.0, 2000, y.size() - 2000)[0]);
      }
      out.push_back(std::move(r));
    }
  }
  return out;
}

LookaheadErrors lookahead_errors() {
  const SimuRecord r = synthetic_simu(11, kGyroMotion, kAccelMotion, 8192);
  const StreamingConfig exact_cfg = StreamingConfig::for_rate(r.fs_hz);
  const auto exact = stream(exact_cfg, r.measured);
  LookaheadErrors res;
  res.fs_hz = r.fs_hz;
  res.exact_delay = StreamingDenoiser(exact_cfg).exact_delay_samples();
  res.exact_size = exact.size();
  for (std::size_t look : std::vector<std::size_t>{0, 50, 100, 150, 200, 250, 300, 350, 400, 464}) {
    StreamingConfig cfg = exact_cfg;
    cfg.lookahead_samples = look;
    const auto out = stream(cfg, r.measured);
    LookaheadError e;
    e.look = look;
    e.out_size = out.size();
    if (e.out_size == res.exact_size) {
      double ss_gyro = 0.0, ss_accel = 0.0;
      std::size_t n = 0;
      for (std::size_t i = 1000; i + res.exact_delay < out.size(); ++i, ++n) {
        const double g = (out[i].dtheta_b_rad - exact[i].dtheta_b_rad).cwiseAbs().maxCoeff() * r.fs_hz;  // rad/s
        const double a = (out[i].dv_b_mps - exact[i].dv_b_mps).cwiseAbs().maxCoeff() * r.fs_hz;          // m/s^2
        e.max_gyro = std::max(e.max_gyro, g);
        e.max_accel = std::max(e.max_accel, a);
        ss_gyro += (out[i].dtheta_b_rad - exact[i].dtheta_b_rad).squaredNorm() / 3 * r.fs_hz * r.fs_hz;
        ss_accel += (out[i].dv_b_mps - exact[i].dv_b_mps).squaredNorm() / 3 * r.fs_hz * r.fs_hz;
      }
      e.rms_gyro = std::sqrt(ss_gyro / static_cast<double>(n));
      e.rms_accel = std::sqrt(ss_accel / static_cast<double>(n));
    }
    res.runs.push_back(e);
  }
  return res;
}

}  // namespace tadds::test

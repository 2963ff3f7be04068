#pragma once
// The measurements behind the denoise module's figures, shared by the tests in tests/denoise (which
// assert on them) and the harness bench/denoise_figures.cpp (which prints them for docs/denoise.md):
// one computation, so the figure quoted is the figure tested. Each function returns every case its
// test loops over, with what the test checks (sizes included); nothing here asserts or prints.
#include <complex>
#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "tadds/core/types.hpp"
#include "tadds/denoise/cascade.hpp"
#include "tadds/denoise/dwt.hpp"
#include "tadds/denoise/streaming.hpp"

namespace tadds::test {

/// max |a[i] - b[i]|; NaN if the sizes differ or any difference is NaN, so that a `<=` check on
/// it fails as a per-sample check would.
double max_abs_diff(const std::vector<double>& a, const std::vector<double>& b);
double rms(const std::vector<double>& a);

// ---- PyWavelets golden vectors (test_golden.cpp) ----------------------------------------------
// Written by tests/denoise/pywt_golden.py; ctest runs it into the build tree (fixture
// denoise_golden_generate), the harness takes the file's path.

struct WavedecCase {
  std::string wavelet, mode, signal;
  int level = 0;
  denoise::Coeffs bands;
  std::vector<double> rec;
};
struct CascadeCase {
  std::string mode, thr, reading, signal;
  int level = 0, d = 0;
  double sigma = 0, t = 0;
  std::vector<double> y;
};
struct Golden {
  std::string header;                                  ///< the file's "#" line: PyWavelets and numpy versions
  std::map<std::string, std::vector<double>> filters;  ///< "db8 dec_lo"
  std::map<std::string, std::vector<double>> signals;
  std::vector<WavedecCase> wavedec;
  std::vector<CascadeCase> cascade;
  std::size_t records = 0, end_count = 0;  ///< equal unless the file is truncated
  std::string error;                       ///< set when the file is missing or malformed
};
Golden load_golden(const std::string& path);

/// Our wavedec of the case's signal and our waverec of PyWavelets' own coefficients, against its.
struct WavedecCheck {
  std::string what;                     ///< "db8 symmetric level 3 n 100"
  std::vector<std::size_t> band_sizes;  ///< of our wavedec
  std::vector<double> band_errors;      ///< max |ours - pywt| per band
  std::size_t rec_size = 0;
  double rec_error = 0;
};
WavedecCheck check_wavedec(const Golden& g, const WavedecCase& c);

/// Our cascade, pass by pass (sigma and T of the last pass) and in the one-call form.
struct CascadeCheck {
  std::string what;
  std::vector<double> y, y_one_call;
  double sigma = 0, threshold = 0;
  double error = 0;  ///< max |y - pywt reference|
};
CascadeCheck check_cascade(const Golden& g, const CascadeCase& c);

// ---- transform (test_dwt.cpp) ------------------------------------------------------------------

/// A random walk plus white noise, n samples.
std::vector<double> random_signal(std::size_t n, unsigned seed);

/// waverec(wavedec(x)) against x for db1-db10, both modes, lengths 1 to 1024, levels 0 to
/// dwt_max_level + 2.
struct Reconstruction {
  std::string what;
  std::size_t n = 0, out_size = 0;  ///< odd lengths come back one longer, as in PyWavelets
  double max_error = 0;             ///< over the first n samples
};
std::vector<Reconstruction> perfect_reconstruction();

// ---- batch cascade (test_cascade.cpp) -----------------------------------------------------------

denoise::ChannelCascade stage1(int level);

/// In-band gain of a linear db8 cascade at f [cycles/sample], averaged over two quadrature input
/// phases so that the aliased image of the decimated transform cancels.
std::complex<double> tone_gain(const denoise::ChannelCascade& c, double f, std::size_t n = 16384);

/// The -6 dB edge of stage 1, L = 1 ... 5, by bisection of |gain| = 0.5 between 0.7 and 1.3 of the
/// nominal edge (valid when the gain brackets 0.5 there). Frequencies in cycles per sample.
struct Stage1Edge {
  int level = 0;
  double nominal = 0;                     ///< 1 / 2^(L+1)
  double gain_below = 0, gain_above = 0;  ///< |gain| at 0.7 and 1.3 x nominal
  double measured = 0;
};
std::vector<Stage1Edge> stage1_edges();

/// The running sum of the removed part, sum(x - y), over 5 min of a 1 g accelerometer channel
/// (symmetric boundary, default cascade): its largest value and mean in each half.
struct RemovedIntegral {
  double max1 = 0, max2 = 0, mean1 = 0, mean2 = 0;  ///< m/s, first / second half
};
RemovedIntegral removed_integral_5min();

/// What each stage-2 reading changes in the stage-1 output (gyro x and accelerometer x channels),
/// relative to its rms; and sigma of the literal reading's pass against the raw signal's.
struct Stage2Change {
  int channel = 0;
  double paper = 0, overlap = 0;
  double raw_sigma = 0, literal_sigma = 0;
};
std::vector<Stage2Change> stage2_changes();

// ---- streaming (test_streaming.cpp) ---------------------------------------------------------------

/// Streams `in` in chunks of `chunk` pushes (draining `out` after each chunk), then flushes.
std::vector<core::ImuIncrement> run_stream(denoise::StreamingDenoiser& d, const std::vector<core::ImuIncrement>& in,
                                           std::size_t chunk);
/// Largest channel difference over samples [from, to).
double max_diff(const std::vector<core::ImuIncrement>& a, const std::vector<core::ImuIncrement>& b,
                std::size_t from = 0, std::size_t to = SIZE_MAX);
/// The batch configuration the stream computes (symmetric boundary).
denoise::CascadeConfig batch_of(const denoise::StreamingConfig& s);

/// 200 Hz defaults (overlap band, window sigma) on 30 s of test data, streamed in chunks of 1, 7
/// and 1000 pushes, against the batch cascade.
struct StreamVsBatch {
  struct Run {
    std::size_t chunk = 0;
    std::vector<core::ImuIncrement> out;
    double max_diff = 0;
  };
  std::vector<core::ImuIncrement> in;
  std::vector<Run> runs;
};
StreamVsBatch stream_vs_batch();

// ---- vibration and motion bands (test_simu_bands.cpp) --------------------------------------------

struct Tone {
  double f_hz;
  double amp;  ///< rate amplitude: rad/s (gyros) or m/s^2 (accelerometers)
};

/// A SIMU record and the motion it measures.
struct SimuRecord {
  double fs_hz = 200.0;
  std::vector<core::ImuIncrement> measured;  ///< motion + vibration + sensor noise
  std::vector<core::ImuIncrement> motion;    ///< motion only (the truth the denoiser should keep)
  std::vector<Tone> gyro_tones, accel_tones;
};

/// Exact increment of A sin(2 pi f t + ph) over [t - dt, t].
double tone_increment(const Tone& k, double ph, double t, double dt);

/// SIMU-like data at fs_hz (2^15 samples, 164 s at 200 Hz), per axis:
///  motion   gyros 0.1, 0.5, 1.5, 3 Hz (0.05, 0.02, 0.01, 0.003 rad/s); accelerometers 1 g on z plus
///           0.05, 0.3, 1, 1.5 Hz (1.0, 0.5, 0.3, 0.1 m/s^2): manoeuvres and turbulence response.
///           The paper's motion bands reach 10 Hz (gyros) and 5 Hz (accelerometers, Table 2); these
///           tones stay where the default cascade keeps amplitude within 1% (motion_band_sweep()
///           measures the whole band, docs/denoise.md has the figures);
///  noise    white, the paper's Table 4: 1.8 deg/(h sqrt(Hz)) and 50 ug/sqrt(Hz);
///  vibration band-limited 20-90 Hz (60 random tones), 0.5 deg/s and 0.3 g rms per axis.
extern const std::vector<Tone> kGyroMotion, kAccelMotion;
SimuRecord synthetic_simu(unsigned seed, const std::vector<Tone>& gyro_tones = kGyroMotion,
                          const std::vector<Tone>& accel_tones = kAccelMotion, std::size_t n = std::size_t{1} << 15,
                          double fs_hz = 200.0);

/// The streaming denoiser over a whole record (push every sample, then flush).
std::vector<core::ImuIncrement> stream(const denoise::StreamingConfig& cfg, const std::vector<core::ImuIncrement>& in);

/// Power of e in [f_lo, f_hi] Hz over samples [from, to) (Hann window; the same window for every
/// signal compared, so ratios are what matters).
double band_power(const std::vector<double>& e, double fs, double f_lo, double f_hi, std::size_t from, std::size_t to);

/// Joint least-squares amplitudes of the tones (and a constant) in y over [from, to).
std::vector<double> tone_amplitudes(const std::vector<double>& y, const std::vector<double>& f_hz, double fs,
                                    std::size_t from, std::size_t to);

/// The streaming denoiser at 200 Hz settings on synthetic_simu(2009); error = output - motion.
struct SimuLikeChannel {
  int channel = 0;                               ///< 0-2 gyros, 3-5 accelerometers
  double vib_factor = 0;                         ///< error power in 20-90 Hz, in / out
  std::vector<std::pair<double, double>> bands;  ///< 0-1, 1-3, 3-5, 5-10, 10-20 Hz
  std::vector<double> band_ratio;                ///< error power out / in per band
  std::vector<double> tone_hz, amp_ratio;        ///< motion tone amplitude out / true
};
struct SimuLikeBands {
  std::size_t in_size = 0, out_size = 0;  ///< channels are measured only when they are equal
  std::vector<SimuLikeChannel> channels;
};
SimuLikeBands simu_like_bands();

/// The simulator's SIMU data (default scenario, seed 20261216) through the streaming denoiser at
/// 200 Hz settings; the motion is the same scenario and seed without vibration.
///  - motion gain of a band = Re(sum Y conj(M)) / sum |M|^2 over its bins, DC excluded: the gain the
///    output applies to the motion (vibration and noise are uncorrelated with it);
///  - vibration: power of (input - motion) over (output - motion) in bands around the modes.
struct SimulatorChannel {
  struct SubBand {
    double lo = 0, hi = 0, gain = 0;
    double share = 0;  ///< of the motion band's motion power
  };
  int channel = 0;
  double f_motion = 0;  ///< top of the motion band: 10 Hz gyros, 5 Hz accelerometers
  double gain_band = 0, gain_0_1 = 0;
  std::vector<SubBand> sub;
  double vib_lo = 0, vib_hi = 0;  ///< the vibration band: 15-30 Hz gyros, 10-30 Hz accelerometers
  double vib = 0;                 ///< error power reduction there
  double vib_8 = 0;               ///< gyros: reduction in 6-10 Hz (the 8 Hz mode, inside their motion band); else 0
};
struct SimulatorBands {
  std::size_t in_size = 0, out_size = 0;  ///< channels are measured only when they are equal
  std::vector<SimulatorChannel> channels;
};
SimulatorBands simulator_bands();

/// Gain of a single probe tone (0.01 rad/s, 0.5 m/s^2) at 1-10 Hz (gyros) and 0.5-5 Hz
/// (accelerometers), on the vibration and noise of synthetic_simu(7) without motion, for four
/// cascade configurations; and the configuration's vibration reduction on that background.
struct SweepResult {
  std::size_t config = 0;  ///< 0 default, 1 stage 1 only, 2 fixed sigma, 3 one level shallower
  std::string name;
  bool gyro = false;
  double vib_factor = 0;  ///< error power in 20-90 Hz, in / out
  std::vector<double> f_hz, gain;
};
std::vector<SweepResult> motion_band_sweep();

/// The look-ahead option against the exact delay on synthetic_simu(11) (8192 samples): the error
/// of each look-ahead's output, as rates, from sample 1000 to the last exactly known one.
struct LookaheadError {
  std::size_t look = 0, out_size = 0;   ///< errors are measured only when out_size is the exact's
  double max_gyro = 0, rms_gyro = 0;    ///< rad/s
  double max_accel = 0, rms_accel = 0;  ///< m/s^2
};
struct LookaheadErrors {
  double fs_hz = 0;
  std::size_t exact_delay = 0, exact_size = 0;
  std::vector<LookaheadError> runs;  ///< look-ahead 0, 50, ..., 400, 464 samples
};
LookaheadErrors lookahead_errors();

}  // namespace tadds::test

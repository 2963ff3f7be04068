// The accuracy figures of the wavelet denoiser that docs/denoise.md quotes, one labelled line each.
// A plain program, not a Google Benchmark: it measures accuracy, not time, and every figure is
// deterministic. The measurements are the ones the tests in tests/denoise assert on
// (tests/denoise/measures/denoise_measures.hpp); this program only prints them.
//
//   denoise_figures [--golden FILE]
//
// FILE is the PyWavelets reference that tests/denoise/pywt_golden.py writes; the default is where
// the ctest fixture denoise_golden_generate of this build tree puts it. Without it the golden lines
// are missing and the exit status is 1. How to build and run: docs/denoise.md, "Reproduce".
#include <cmath>
#include <cstring>
#include <iostream>
#include <string>

#include "denoise_measures.hpp"

using namespace tadds::test;

namespace {

/// The larger of a and b, NaN if either is (std::max would drop a NaN in b).
double worse(double a, double b) {
  return std::isnan(a) || b <= a ? a : b;
}

const char* axis_kind(int channel) {
  return channel < 3 ? "gyro" : "accel";
}

void section(const char* title) {
  std::cout << "\n# " << title << "\n";
}

/// docs/denoise.md, "Transform and boundary modes". False if the golden file is unusable.
bool golden_figures(const std::string& path) {
  section("PyWavelets golden vectors (test PywtGolden)");
  const Golden g = load_golden(path);
  if (!g.error.empty() || g.records != g.end_count) {
    std::cerr << "denoise_figures: " << (g.error.empty() ? path + " is truncated" : g.error) << "\n";
    return false;
  }
  std::cout << g.header << "\n";
  double worst_dec = 0.0, worst_rec = 0.0;
  for (const WavedecCase& c : g.wavedec) {
    const WavedecCheck r = check_wavedec(g, c);
    for (double e : r.band_errors) worst_dec = worse(worst_dec, e);
    worst_rec = worse(worst_rec, r.rec_error);
  }
  std::cout << "FIGURE golden: " << g.wavedec.size() << " wavedec cases, worst |wavedec - pywt| = " << worst_dec
            << ", worst |waverec - pywt| = " << worst_rec << "\n";
  double worst = 0.0;
  for (const CascadeCase& c : g.cascade) worst = worse(worst, check_cascade(g, c).error);
  std::cout << "FIGURE golden: " << g.cascade.size() << " cascade cases, worst |cascade - pywt reference| = " << worst
            << "\n";
  return true;
}

void transform_figures() {
  section("perfect reconstruction (test Dwt.PerfectReconstruction)");
  double worst = 0.0;
  for (const Reconstruction& r : perfect_reconstruction()) worst = worse(worst, r.max_error);
  std::cout << "FIGURE perfect reconstruction: worst |waverec(wavedec(x)) - x| = " << worst << "\n";
}

/// docs/denoise.md, "The model", "Stage 2: which reading" and "Increments, not rates".
void cascade_figures() {
  const double fs = 200.0;
  section("stage-1 edge (test Cascade.Stage1EdgeIsWithin5PercentOfFsOver2PowLPlus1)");
  for (const Stage1Edge& e : stage1_edges())
    std::cout << "FIGURE stage-1 -6 dB edge, L = " << e.level << ": " << e.measured * fs
              << " Hz at 200 Hz (Fs/2^(L+1) = " << e.nominal * fs << " Hz, ratio " << e.measured / e.nominal << ")\n";

  section("stage 2 readings (test Cascade.PaperTextReadingIsAlmostANoOpAndTheOverlapBandReadingIsNot)");
  for (const Stage2Change& r : stage2_changes())
    std::cout << "FIGURE stage 2 change relative to rms(stage 1), channel " << r.channel << ": paper-text " << r.paper
              << ", overlap-band " << r.overlap << "\n";

  section("integral (test Cascade.IntegralIsPreserved)");
  const RemovedIntegral r = removed_integral_5min();
  std::cout << "FIGURE integral over 5 min (accelerometer z, 1 g): max |sum(x - y)| " << r.max1 << " / " << r.max2
            << " m/s, mean " << r.mean1 << " / " << r.mean2 << " m/s (first / second half)\n";
}

/// docs/denoise.md, "Streaming" and "Accuracy versus delay".
void streaming_figures() {
  section("stream vs batch (test Streaming.EqualsBatchForChunkSizes1And7And1000)");
  for (const auto& run : stream_vs_batch().runs)
    std::cout << "FIGURE stream vs batch (overlap-band, window sigma), chunk " << run.chunk
              << ": max |diff| = " << run.max_diff << "\n";

  section("look-ahead (test SimuBands.LookaheadErrorAgainstDelay)");
  const LookaheadErrors r = lookahead_errors();
  for (const LookaheadError& e : r.runs)
    std::cout << "FIGURE look-ahead " << e.look << " samples (" << static_cast<double>(e.look) / r.fs_hz
              << " s): gyro max " << e.max_gyro << " rms " << e.rms_gyro << " rad/s; accel max " << e.max_accel
              << " rms " << e.rms_accel << " m/s^2 (against the exact " << r.exact_delay << "-sample delay)\n";
}

/// docs/denoise.md, "Measured vibration-band and motion-band figures".
void band_figures() {
  section("SIMU-like data (test SimuBands.VibrationBandPowerFallsAndMotionTonesKeepTheirAmplitude)");
  for (const SimuLikeChannel& ch : simu_like_bands().channels) {
    std::cout << "FIGURE SIMU-like " << axis_kind(ch.channel) << " axis " << ch.channel % 3
              << ": vibration-band (20-90 Hz) error power / " << ch.vib_factor << " (" << 10 * std::log10(ch.vib_factor)
              << " dB); error power out/in";
    for (std::size_t b = 0; b < ch.bands.size(); ++b)
      std::cout << " " << ch.bands[b].first << "-" << ch.bands[b].second << " Hz: " << ch.band_ratio[b];
    std::cout << "; motion amplitude out/true";
    for (std::size_t k = 0; k < ch.tone_hz.size(); ++k) std::cout << " " << ch.tone_hz[k] << " Hz: " << ch.amp_ratio[k];
    std::cout << "\n";
  }

  section("motion-band gain sweep (test SimuBands.MotionBandGainSweep)");
  for (const SweepResult& k : motion_band_sweep()) {
    const char* kind = k.gyro ? "gyro" : "accel";
    std::cout << "FIGURE vibration-band (20-90 Hz) error power reduction, " << k.name << ", " << kind << ": "
              << k.vib_factor << " (" << 10 * std::log10(k.vib_factor) << " dB)\n";
    std::cout << "FIGURE motion-band gain, " << k.name << ", " << kind << ":";
    for (std::size_t i = 0; i < k.f_hz.size(); ++i) std::cout << " " << k.f_hz[i] << " Hz: " << k.gain[i];
    std::cout << "\n";
  }

  section("simulator's SIMU data (test SimuBands.OnTheSimulatorsSimuData)");
  for (const SimulatorChannel& ch : simulator_bands().channels) {
    std::cout << "FIGURE simulator " << axis_kind(ch.channel) << " axis " << ch.channel % 3 << ": motion gain 0-"
              << ch.f_motion << " Hz " << ch.gain_band << " (";
    for (const auto& sb : ch.sub)
      std::cout << sb.lo << "-" << sb.hi << " Hz: " << sb.gain << " at " << sb.share << " of the motion power; ";
    std::cout << "); vibration error power reduced by " << ch.vib << " (" << 10 * std::log10(ch.vib) << " dB) in "
              << ch.vib_lo << "-" << ch.vib_hi << " Hz";
    if (ch.channel < 3) std::cout << ", by " << ch.vib_8 << " in 6-10 Hz (the 8 Hz mode, inside the gyro motion band)";
    std::cout << "\n";
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::string golden = TADDS_DENOISE_GOLDEN;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--golden") == 0 && i + 1 < argc) {
      golden = argv[++i];
    } else {
      const bool help = std::strcmp(argv[i], "--help") == 0;
      (help ? std::cout : std::cerr) << "usage: denoise_figures [--golden FILE]\n"
                                        "  FILE: PyWavelets reference from tests/denoise/pywt_golden.py (default "
                                     << TADDS_DENOISE_GOLDEN << ")\n";
      return help ? 0 : 2;
    }
  }
  std::cout << "# Accuracy figures of the wavelet denoiser (docs/denoise.md); deterministic.\n";
  const bool golden_ok = golden_figures(golden);
  transform_figures();
  cascade_figures();
  streaming_figures();
  band_figures();
  return golden_ok ? 0 : 1;
}

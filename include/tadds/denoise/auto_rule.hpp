#pragma once
// The data's own answer to "denoise or not" (docs/denoise.md, "denoise: auto").
//
// The cascade's first stage removes everything above its edges f_e = fs / 2^(L+1) (12.5 Hz for the
// gyros, L = 3, and 6.25 Hz for the accelerometers, L = 4, at 200 Hz). Whatever it removes there
// beyond the sensor's white noise is the only thing it can improve the filter on (below the edges
// it keeps the signal, and the white noise above them adds almost nothing to the integrated angle
// and velocity errors). So the rule measures, on a probe window of raw rates w = dθ/dt and
// specific forces f = dv/dt, the power above each edge and compares it with what the sensor's
// white noise alone puts there:
//
//   P_hi   = Σ_{k : f_k > f_e} |X_k|² · 2 / (N Σ w_n²)     (Hann-windowed DFT of the detrended series)
//   P_wn   = N_w² fs (1 − 2 f_e / fs)                       (white noise of density N_w [unit/√Hz]:
//                                                            var of a rate sample N_w² fs, flat to fs/2)
//   ρ      = max over the axes of P_hi / P_wn                (per channel group)
//
// Denoise when max(ρ_gyro, ρ_accel) > on_ratio. A stream with nothing but sensor noise above the
// edges gives ρ ≈ 1; vibration or pickup above them gives ρ in the hundreds to millions.
// The rule cannot tell motion of the SIMU from a disturbance of its outputs (on one SIMU's data
// nothing can): both are removed when denoising is on (docs/results.md, the regime map, for what
// that costs and gains).

#include <cstddef>
#include <string>
#include <vector>

#include "tadds/core/types.hpp"
#include "tadds/denoise/cascade.hpp"

namespace tadds::denoise {

struct AutoRuleConfig {
  double probe_s = 2.56;          ///< raw data the rule looks at [s] (512 samples at 200 Hz)
  double on_ratio = 4.0;          ///< denoise when the power above an edge exceeds the white noise's by this factor
  std::size_t min_samples = 128;  ///< fewer: the rule does not decide and denoising stays off
  void validate() const;          ///< throws tadds::Error naming the field
};

struct AutoDecision {
  bool on = false;
  bool decided = false;     ///< false: too few samples (on = false)
  std::size_t samples = 0;  ///< samples the rule looked at
  double gyro_edge_hz = 0.0, accel_edge_hz = 0.0;
  core::Vec3 gyro_ratio = core::Vec3::Zero();  ///< P_hi / P_wn per axis
  core::Vec3 accel_ratio = core::Vec3::Zero();
  /// One line for a log: the ratios, the edges and the decision.
  std::string describe() const;
};

/// The rule on consecutive raw samples of one sensor (uniform rate c.fs_hz). The white-noise
/// densities are the installation's (rad/s/√Hz, m/s²/√Hz per axis); an axis with density 0 is
/// skipped (no reference).
AutoDecision decide_denoise(const std::vector<core::ImuIncrement>& raw, const CascadeConfig& c,
                            const core::Vec3& gyro_noise_radps_rthz, const core::Vec3& accel_noise_mps2_rthz,
                            const AutoRuleConfig& rule = {});

}  // namespace tadds::denoise

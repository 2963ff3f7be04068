#include "tadds/denoise/auto_rule.hpp"

#include <cmath>

#include <fmt/format.h>

#include "tadds/core/error.hpp"
#include "tadds/core/units.hpp"

namespace tadds::denoise {

void AutoRuleConfig::validate() const {
  if (!(probe_s > 0.0 && probe_s <= 60.0))
    throw Error(fmt::format("denoise auto rule: probe_s = {} s outside (0, 60]", probe_s));
  if (!(on_ratio >= 1.0 && std::isfinite(on_ratio)))
    throw Error(fmt::format("denoise auto rule: on_ratio = {} must be finite and >= 1", on_ratio));
  if (min_samples < 32) throw Error(fmt::format("denoise auto rule: min_samples = {} below 32", min_samples));
}

namespace {

constexpr double kPi = units::kPi;

/// Power above f_edge of a series, Hann-windowed DFT of the series minus its least-squares line,
/// as the variance it contributes (see the header).
double power_above(const std::vector<double>& x, double fs_hz, double f_edge_hz, const std::vector<double>& cos_t,
                   const std::vector<double>& sin_t, const std::vector<double>& win) {
  const std::size_t n = x.size();
  // detrend: x - (a + b (i - m))
  const double m = 0.5 * static_cast<double>(n - 1);
  double sx = 0.0, sxi = 0.0, sii = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double u = static_cast<double>(i) - m;
    sx += x[i];
    sxi += x[i] * u;
    sii += u * u;
  }
  const double a = sx / static_cast<double>(n), b = sxi / sii;
  std::vector<double> y(n);
  double sw2 = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    y[i] = (x[i] - a - b * (static_cast<double>(i) - m)) * win[i];
    sw2 += win[i] * win[i];
  }
  const std::size_t k0 = static_cast<std::size_t>(std::floor(f_edge_hz * static_cast<double>(n) / fs_hz)) + 1;
  double p = 0.0;
  for (std::size_t k = k0; 2 * k <= n; ++k) {
    double re = 0.0, im = 0.0;
    std::size_t idx = 0;  // (k i) mod n
    for (std::size_t i = 0; i < n; ++i) {
      re += y[i] * cos_t[idx];
      im -= y[i] * sin_t[idx];
      idx += k;
      if (idx >= n) idx -= n;
    }
    // both sides of the spectrum, except the Nyquist bin which is its own mirror
    p += (2 * k == n ? 1.0 : 2.0) * (re * re + im * im);
  }
  return p / (static_cast<double>(n) * sw2);
}

}  // namespace

AutoDecision decide_denoise(const std::vector<core::ImuIncrement>& raw, const CascadeConfig& c,
                            const core::Vec3& gyro_noise_radps_rthz, const core::Vec3& accel_noise_mps2_rthz,
                            const AutoRuleConfig& rule) {
  rule.validate();
  AutoDecision d;
  d.samples = raw.size();
  const double fs = c.fs_hz;
  d.gyro_edge_hz = fs / std::ldexp(1.0, c.gyro_level + 1);
  d.accel_edge_hz = fs / std::ldexp(1.0, c.accel_level + 1);
  if (raw.size() < rule.min_samples) return d;
  const std::size_t n = raw.size();
  std::vector<double> cos_t(n), sin_t(n), win(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double ph = 2.0 * kPi * static_cast<double>(i) / static_cast<double>(n);
    cos_t[i] = std::cos(ph);
    sin_t[i] = std::sin(ph);
    win[i] = 0.5 - 0.5 * std::cos(ph);  // periodic Hann
  }
  std::vector<double> x(n);
  for (int ax = 0; ax < 3; ++ax) {
    const auto ratio = [&](auto value, double density, double edge) {
      if (!(density > 0.0)) return 0.0;
      for (std::size_t i = 0; i < n; ++i) x[i] = value(raw[i]);
      const double white = density * density * fs * (1.0 - 2.0 * edge / fs);
      return power_above(x, fs, edge, cos_t, sin_t, win) / white;
    };
    d.gyro_ratio[ax] = ratio([ax](const core::ImuIncrement& s) { return s.dtheta_b_rad[ax] / s.dt_s; },
                             gyro_noise_radps_rthz[ax], d.gyro_edge_hz);
    d.accel_ratio[ax] = ratio([ax](const core::ImuIncrement& s) { return s.dv_b_mps[ax] / s.dt_s; },
                              accel_noise_mps2_rthz[ax], d.accel_edge_hz);
  }
  d.decided = true;
  d.on = std::max(d.gyro_ratio.maxCoeff(), d.accel_ratio.maxCoeff()) > rule.on_ratio;
  return d;
}

std::string AutoDecision::describe() const {
  if (!decided) return fmt::format("denoise auto: {} samples are too few to decide: off", samples);
  return fmt::format(
      "denoise auto: power above the cascade's edges over {} samples, against the sensor's white noise: gyros "
      "(> {:g} Hz) {:.3g}/{:.3g}/{:.3g}, accelerometers (> {:g} Hz) {:.3g}/{:.3g}/{:.3g}: {}",
      samples, gyro_edge_hz, gyro_ratio.x(), gyro_ratio.y(), gyro_ratio.z(), accel_edge_hz, accel_ratio.x(),
      accel_ratio.y(), accel_ratio.z(), on ? "on" : "off");
}

}  // namespace tadds::denoise

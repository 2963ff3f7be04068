#include "tadds/pipeline/vibration_meter.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "tadds/core/error.hpp"
#include "tadds/core/markov.hpp"
#include "tadds/core/units.hpp"

namespace tadds::pipeline {

VibrationMeter::VibrationMeter(const Config& c) : cfg_(c) {
  if (!(c.fs_hz > 0.0) || !(c.corner_hz > 0.0 && c.corner_hz < 0.5 * c.fs_hz) || !(c.memory_s > 0.0) ||
      !(c.settle_s >= 0.0) || !(c.mode_memory_s > 0.0) || !(c.min_mean_s > 0.0) || c.angle_mean_samples < 1 ||
      c.angle_mean_samples > kMaxMean || !(c.rectification_tau_s > 0.0) ||
      !(c.probe_corner_hz >= 0.0 && c.probe_corner_hz < 0.5 * c.fs_hz))
    throw Error(
        "vibration meter: need fs_hz > 0, 0 < corner_hz < fs/2, memory_s > 0, settle_s >= 0, mode_memory_s > 0, "
        "min_mean_s > 0, 1 <= angle_mean_samples <= " +
        std::to_string(kMaxMean) + ", rectification_tau_s > 0, 0 <= probe_corner_hz < fs/2 (got " +
        std::to_string(c.fs_hz) + ", " + std::to_string(c.corner_hz) + ", " + std::to_string(c.memory_s) + ", " +
        std::to_string(c.settle_s) + ", " + std::to_string(c.mode_memory_s) + ", " + std::to_string(c.min_mean_s) +
        ", " + std::to_string(c.angle_mean_samples) + ", " + std::to_string(c.rectification_tau_s) + ", " +
        std::to_string(c.probe_corner_hz) + ")");
  dt_ = 1.0 / c.fs_hz;
  hp_ = high_pass(c.corner_hz, c.fs_hz);
  if (c.probe_corner_hz > 0.0) probe_hp_ = high_pass(c.probe_corner_hz, c.fs_hz);
  rect_a_ = std::exp(-dt_ / c.rectification_tau_s);
  rect_scale_ = (1.0 + rect_a_) / ((1.0 - rect_a_) * dt_);
  if (c.estimate_mode) n_lags_ = std::min(kMaxLag, static_cast<int>(std::ceil(c.fs_hz / c.corner_hz)) + 2);
}

VibrationMeter::Biquad VibrationMeter::high_pass(double corner_hz, double fs_hz) {
  const double k = std::tan(units::kPi * corner_hz / fs_hz);
  Biquad q;
  q.n0 = 1.0 / (1.0 + std::sqrt(2.0) * k + k * k);
  q.a1 = 2.0 * (k * k - 1.0) * q.n0;
  q.a2 = (1.0 - std::sqrt(2.0) * k + k * k) * q.n0;
  return q;
}

double VibrationMeter::section(Section& f, const Biquad& q, double x) {
  const double y = q.n0 * (x - 2.0 * f.x1 + f.x2) - q.a1 * f.y1 - q.a2 * f.y2;
  f.x2 = f.x1;
  f.x1 = x;
  f.y2 = f.y1;
  f.y1 = y;
  return y;
}

double VibrationMeter::step(Channel& c, const Biquad& q, double increment) {
  c.sum += increment;
  const double y = section(c.hp2, q, section(c.hp1, q, c.sum));
  if (std::abs(c.sum) > 1e3) {  // re-base: b0 + b1 + b2 = 0, a constant does not reach y
    c.hp1.x1 -= c.sum;
    c.hp1.x2 -= c.sum;
    c.sum = 0.0;
  }
  return y;
}

void VibrationMeter::push(const core::ImuIncrement& s) {
  ++n_;
  const bool settled = static_cast<double>(n_) * dt_ > cfg_.settle_s;
  if (settled) ++n_mean_;
  // the mean of the samples since settling until the memory is full, then exponential
  const double alpha = settled ? std::max(1.0 / static_cast<double>(n_mean_), dt_ / cfg_.memory_s) : 0.0;
  const int n = cfg_.angle_mean_samples;
  // the mean of the last n high-passed angles (a running sum, re-summed each lap)
  const auto mean_of = [n](Mean& m, double y) {
    m.sum += y - m.ring[m.at];
    m.ring[m.at] = y;
    if (++m.at == n) {
      m.at = 0;
      m.sum = 0.0;
      for (int i = 0; i < n; ++i) m.sum += m.ring[i];
    }
    return m.sum / n;
  };
  core::Vec3 angle, vel;
  for (int a = 0; a < 3; ++a) {
    const double ya = angle[a] = step(ch_[a], hp_, s.dtheta_b_rad[a]);
    const double yv = vel[a] = step(ch_[3 + a], hp_, s.dv_b_mps[a]);
    if (n > 1) {
      const double mean = mean_of(mean_[a], ya);
      var_angle_mean_[a] += alpha * (mean * mean - var_angle_mean_[a]);
    }
    if (cfg_.probe_corner_hz > 0.0) {
      const double yp = step(probe_[a], probe_hp_, s.dtheta_b_rad[a]);
      var_probe_[a] += alpha * (yp * yp - var_probe_[a]);
      if (n > 1) {
        const double mean = mean_of(probe_mean_[a], yp);
        var_probe_mean_[a] += alpha * (mean * mean - var_probe_mean_[a]);
      }
    }
    if (n_lags_ > 0 && settled) {  // r(k) once K + 1 settled angles are in the ring
      Lags& l = lags_[a];
      l.ring[l.at] = ya;
      if (n_mean_ > static_cast<std::uint64_t>(n_lags_)) {
        const double beta = std::max(1.0 / static_cast<double>(n_acov_ + 1), dt_ / cfg_.mode_memory_s);
        const int len = n_lags_ + 1;
        for (int k = 0; k <= n_lags_; ++k) {
          const int j = l.at - k < 0 ? l.at - k + len : l.at - k;
          l.acov[k] += beta * (ya * l.ring[j] - l.acov[k]);
        }
      }
      l.at = l.at + 1 == n_lags_ + 1 ? 0 : l.at + 1;
    }
    var_angle_[a] += alpha * (ya * ya - var_angle_[a]);
    var_vel_[a] += alpha * (yv * yv - var_vel_[a]);
  }
  if (n_lags_ > 0 && n_mean_ > static_cast<std::uint64_t>(n_lags_)) ++n_acov_;
  if (cfg_.estimate_rectification && settled) {
    if (n_mean_ > 1) {  // products of two settled samples
      const core::Vec3 coning = 0.5 * prev_angle_.cross(angle);
      const core::Vec3 sculling = 0.5 * (prev_angle_ + angle).cross(vel - prev_vel_);
      lp_coning_ = rect_a_ * lp_coning_ + (1.0 - rect_a_) * coning;
      lp_sculling_ = rect_a_ * lp_sculling_ + (1.0 - rect_a_) * sculling;
      if (static_cast<double>(n_mean_) * dt_ > 3.0 * cfg_.rectification_tau_s) {  // the low-pass's start-up
        const double gamma = std::max(1.0 / static_cast<double>(++n_rect_), dt_ / cfg_.mode_memory_s);
        var_coning_ += gamma * (lp_coning_.cwiseAbs2() - var_coning_);
        var_sculling_ += gamma * (lp_sculling_.cwiseAbs2() - var_sculling_);
      }
    }
    prev_angle_ = angle;
    prev_vel_ = vel;
  }
}

std::array<VibrationMeter::Mode, 3> VibrationMeter::angular_modes() const {
  std::array<Mode, 3> out{};
  if (n_lags_ == 0 || n_acov_ < static_cast<std::uint64_t>(n_lags_)) return out;
  for (int a = 0; a < 3; ++a) {
    const double* r = lags_[a].acov;
    if (!(r[0] > 0.0)) continue;
    // the first negative lag, then the first local maximum after it
    int k = 1;
    while (k < n_lags_ && r[k] >= 0.0) ++k;
    while (k < n_lags_ && !(r[k] >= r[k - 1] && r[k] >= r[k + 1])) ++k;
    if (k >= n_lags_ || k < 4) continue;
    const double ym = r[k - 1] / r[0], y0 = r[k] / r[0], yp = r[k + 1] / r[0];
    const double curv = ym - 2.0 * y0 + yp;
    const double d = curv < 0.0 ? std::clamp(0.5 * (ym - yp) / curv, -0.5, 0.5) : 0.0;
    const double rho = y0 - 0.25 * (ym - yp) * d;
    if (!(rho > 0.05)) continue;
    const double tp = (k + d) * dt_;
    const double lambda = -std::log(std::min(rho, 1.0 - 1e-9));
    double xi = lambda / std::sqrt(4.0 * units::kPi * units::kPi + lambda * lambda);
    double td = tp;
    if (cfg_.bandpass_modes) {
      // the band-pass form peaks at τ_p = T_d (1 − ξ/π) with ρ(τ_p) = e^{−ξω τ_p} (both to
      // < 0.1 % up to ξ = 0.2): λ = 2πξ (1 − ξ/π)/√(1 − ξ²), solved as a fixed point; the map is a
      // contraction by about ξ/π, so 8 steps leave < 1e-9 of ξ up to ξ = 0.2
      for (int it = 0; it < 8; ++it)
        xi = lambda * std::sqrt(1.0 - xi * xi) / (2.0 * units::kPi * (1.0 - xi / units::kPi));
      td = tp / (1.0 - xi / units::kPi);
    }
    // at least 0.005: a pure tone (ξ → 0) would leave the filter's mode without process noise
    xi = std::max(0.005, xi);
    const double f = 1.0 / (td * std::sqrt(1.0 - xi * xi));
    if (f < 2.0 * cfg_.corner_hz) continue;
    // the share of the angle's variance above f_c: of x (resonance) or of ẋ (band-pass)
    const core::GaussMarkov gm = core::GaussMarkov::resonant2(f, xi, 1.0);
    const double share = cfg_.bandpass_modes ? gm.variance_above(cfg_.corner_hz, 1) / gm.p_inf()(1, 1)
                                             : gm.variance_above(cfg_.corner_hz);
    if (!(share > 0.0)) continue;
    out[a] = Mode{true, f, xi, std::sqrt(r[0] / share), cfg_.bandpass_modes};
  }
  return out;
}

void VibrationMeter::reset() {
  for (Channel& c : ch_) c = Channel{};
  for (Mean& m : mean_) m = Mean{};
  for (Channel& c : probe_) c = Channel{};
  for (Mean& m : probe_mean_) m = Mean{};
  var_probe_.setZero();
  var_probe_mean_.setZero();
  for (Lags& l : lags_) l = Lags{};
  n_acov_ = 0;
  var_angle_.setZero();
  var_angle_mean_.setZero();
  var_vel_.setZero();
  prev_angle_.setZero();
  prev_vel_.setZero();
  lp_coning_.setZero();
  lp_sculling_.setZero();
  var_coning_.setZero();
  var_sculling_.setZero();
  n_ = n_mean_ = n_rect_ = 0;
}

}  // namespace tadds::pipeline

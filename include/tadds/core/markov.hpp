#pragma once
// Linear Gauss-Markov processes of order n = 1..3 for wing flexure and vibration, discretised
// exactly: with the state s = [x, ẋ, …, x^(n−1)] and
//     x^(n) + a_{n−1} x^(n−1) + … + a_0 x = w,   w white, two-sided PSD q,
// ṡ = A s + B w (A in companion form, B = e_n), the step T has Φ = e^{AT} and
// Q_d = ∫_0^T e^{As} B q Bᵀ e^{Aᵀs} ds (Van Loan's matrix exponential); the stationary covariance
// P∞ solves A P + P Aᵀ + B q Bᵀ = 0. Shapes used by the simulator:
//  - critically damped, (s + β)^n: flexure. n = 2: angular flexure (paper §4.1, Kain & Cloutier
//    1989), R(τ) = σ² e^{−β|τ|}(1 + β|τ|), β = 2.146/τ_c, q = 4β³σ²; n = 3: linear flexure,
//    R(τ) = σ² e^{−β|τ|}(1 + β|τ| + β²τ²/3), β = 2.905/τ_c. τ_c is the 1/e correlation time.
//  - resonant, s² + 2ξω s + ω² (angular vibration) and (s + ω)(s² + 2ξω s + ω²) (linear
//    vibration: the extra pole makes the acceleration a continuous state the accelerometers see).
// The scale q follows from the requested standard deviation of x (or of ẍ) through P∞.

#include <Eigen/Core>

namespace tadds::core {

using MatN = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 3, 3>;
using VecN = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 3, 1>;

/// expm of a small square matrix (scaling and squaring, Taylor to order 18): exact to rounding.
Eigen::MatrixXd expm(const Eigen::MatrixXd& m);

class GaussMarkov {
 public:
  /// (s + β)^order with β from the 1/e correlation time; `sigma` is the standard deviation of x.
  static GaussMarkov critically_damped(int order, double sigma, double tau_c_s);
  /// s² + 2ξω s + ω², ω = 2π f; `sigma` is the standard deviation of x.
  static GaussMarkov resonant2(double freq_hz, double damping, double sigma);
  /// (s + ω)(s² + 2ξω s + ω²); `sigma_acc` is the standard deviation of ẍ.
  static GaussMarkov resonant3_accel(double freq_hz, double damping, double sigma_acc);
  /// From the characteristic polynomial s^n + coeffs[n−1] s^(n−1) + … + coeffs[0] and q.
  GaussMarkov(const VecN& coeffs, double q);

  int order() const { return static_cast<int>(a_.rows()); }
  const MatN& a() const { return a_; }
  double q() const { return q_; }
  /// Stationary covariance of the state.
  const MatN& p_inf() const { return p_; }
  /// Autocorrelation of x at lag τ, normalised: R(τ)/R(0).
  double autocorrelation(double tau_s) const;
  /// Variance of state component `k` (0: x, 1: ẋ, ...) after a fourth-order high-pass at
  /// `corner_hz`, two second-order Butterworth sections, |H(f)|² = (u⁴ / (1 + u⁴))² with u = f/f_c
  /// (the analog form of pipeline::VibrationMeter's): (1/π) ∫₀^∞ S_k(ω) |H|² dω with
  /// S_k(ω) = q ω^{2k} / |p(iω)|² (p the characteristic polynomial), integrated numerically
  /// (relative error < 1e-6).
  double variance_above(double corner_hz, int k = 0) const;
  /// The same for the mean of `mean_samples` consecutive samples at `fs_hz` (the high-passed x
  /// averaged over a match interval): |H|² times |sin(Nω/2f_s) / (N sin(ω/2f_s))|².
  double variance_above_mean(double corner_hz, int mean_samples, double fs_hz, int k = 0) const;
  /// Smallest lag at which R(τ)/R(0) = 1/e (throws if there is none within 1000 / |a_0|^(1/n)).
  double correlation_time_s() const;
  /// β·τ_c of (s + β)^n: 1, 2.1462, 2.9046 for n = 1, 2, 3 (computed, not tabulated).
  static double critically_damped_beta_tau(int order);

  /// Exact discretisation at step T: s_{k+1} = Φ s_k + L z_k, z_k ~ N(0, I), L Lᵀ = Q_d.
  struct Discrete {
    MatN phi, l;
  };
  Discrete discretize(double step_s) const;

  /// L with L Lᵀ = P∞ (to draw a stationary state as L z, z ~ N(0, I)).
  MatN stationary_sqrt() const;
  /// A state drawn from the stationary distribution; `rng.normal()` gives N(0, 1) draws.
  template <class Rng>
  VecN draw_stationary(Rng& rng) const {
    VecN z(order());
    for (Eigen::Index i = 0; i < z.size(); ++i) z(i) = rng.normal();
    return stationary_sqrt() * z;
  }

 private:
  MatN a_;
  double q_ = 0.0;
  MatN p_;
};

}  // namespace tadds::core

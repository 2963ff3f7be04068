#include "tadds/core/markov.hpp"

#include <fmt/format.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <cmath>
#include <complex>
#include <string>

#include "tadds/core/error.hpp"
#include "tadds/core/units.hpp"

namespace tadds::core {

Eigen::MatrixXd expm(const Eigen::MatrixXd& m) {
  const double norm = m.cwiseAbs().rowwise().sum().maxCoeff();
  int squarings = 0;
  if (norm > 0.5) squarings = static_cast<int>(std::ceil(std::log2(norm / 0.5)));
  const Eigen::MatrixXd x = m / std::ldexp(1.0, squarings);
  Eigen::MatrixXd term = Eigen::MatrixXd::Identity(m.rows(), m.cols());
  Eigen::MatrixXd sum = term;
  for (int k = 1; k <= 18; ++k) {  // |x| <= 0.5: the remainder is below 0.5^19/19! ~ 1e-23
    term = term * x / static_cast<double>(k);
    sum += term;
  }
  for (int i = 0; i < squarings; ++i) sum = sum * sum;
  return sum;
}

namespace {

MatN companion(const VecN& c) {
  const auto n = c.size();
  MatN a = MatN::Zero(n, n);
  for (Eigen::Index i = 0; i + 1 < n; ++i) a(i, i + 1) = 1.0;
  for (Eigen::Index j = 0; j < n; ++j) a(n - 1, j) = -c(j);
  return a;
}

// Solves A P + P Aᵀ + B q Bᵀ = 0 (B = e_n) by the Kronecker form, on the state scaled by
// D = diag(1, s, s², …), s = |a_0|^(1/n), which makes the companion matrix O(s) everywhere (the
// unscaled system mixes entries of β⁰…β⁶ and loses digits).
MatN lyapunov_scaled(const MatN& a, double q);
MatN lyapunov(const MatN& a_in, double q) {
  const auto n = a_in.rows();
  const double sc = std::pow(std::abs(a_in(n - 1, 0)), 1.0 / static_cast<double>(n));
  MatN d = MatN::Zero(n, n), di = MatN::Zero(n, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    d(i, i) = std::pow(sc, static_cast<double>(i));
    di(i, i) = 1.0 / d(i, i);
  }
  // x = D x̃: x̃' = D⁻¹ A D x̃ + D⁻¹ B w, and D⁻¹ B = B / s^(n−1).
  const MatN at = di * a_in * d / sc;  // divided by s as well: O(1) entries
  const double qt = q / std::pow(sc, 2.0 * static_cast<double>(n - 1)) / sc;
  const MatN pt = lyapunov_scaled(at, qt);
  return d * pt * d;
}

MatN lyapunov_scaled(const MatN& a, double q) {
  const auto n = a.rows();
  Eigen::MatrixXd k = Eigen::MatrixXd::Zero(n * n, n * n);
  const Eigen::MatrixXd id = Eigen::MatrixXd::Identity(n, n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j)
      for (Eigen::Index r = 0; r < n; ++r) {
        // vec(A P) = (I ⊗ A) vec P, vec(P Aᵀ) = (A ⊗ I) vec P, column-major vec.
        k(i + j * n, r + j * n) += a(i, r);
        k(i + j * n, i + r * n) += a(j, r);
      }
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n * n);
  rhs((n - 1) + (n - 1) * n) = -q;
  const Eigen::VectorXd p = k.fullPivLu().solve(rhs);
  MatN out(n, n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j) out(i, j) = p(i + j * n);
  return 0.5 * (out + out.transpose());
}

VecN binomial_poly(int order, double beta) {
  // (s + β)^n: coefficient of s^j is C(n, j) β^(n−j).
  VecN c(order);
  for (int j = 0; j < order; ++j) {
    double binom = 1.0;
    for (int i = 0; i < j; ++i) binom = binom * (order - i) / (i + 1);
    c(j) = binom * std::pow(beta, order - j);
  }
  return c;
}

}  // namespace

GaussMarkov::GaussMarkov(const VecN& coeffs, double q) : a_(companion(coeffs)), q_(q) {
  if (coeffs.size() < 1 || coeffs.size() > 3) throw Error("GaussMarkov: order must be 1..3");
  if (!(q >= 0.0) || !std::isfinite(q)) throw Error("GaussMarkov: driving noise PSD must be finite and >= 0");
  Eigen::EigenSolver<Eigen::MatrixXd> es{Eigen::MatrixXd(a_)};
  if (es.eigenvalues().real().maxCoeff() >= 0.0) throw Error("GaussMarkov: the process is not stable");
  p_ = lyapunov(a_, q_);
}

double GaussMarkov::critically_damped_beta_tau(int order) {
  static const double c[3] = {GaussMarkov(binomial_poly(1, 1.0), 1.0).correlation_time_s(),
                              GaussMarkov(binomial_poly(2, 1.0), 1.0).correlation_time_s(),
                              GaussMarkov(binomial_poly(3, 1.0), 1.0).correlation_time_s()};
  if (order < 1 || order > 3) throw Error("GaussMarkov: order must be 1..3");
  return c[order - 1];
}

GaussMarkov GaussMarkov::critically_damped(int order, double sigma, double tau_c_s) {
  if (!(tau_c_s > 0.0) || !std::isfinite(tau_c_s)) throw Error("GaussMarkov: correlation time must be > 0");
  if (!(sigma >= 0.0) || !std::isfinite(sigma)) throw Error("GaussMarkov: sigma must be finite and >= 0");
  const double beta = critically_damped_beta_tau(order) / tau_c_s;
  const VecN c = binomial_poly(order, beta);
  const GaussMarkov unit(c, 1.0);
  return GaussMarkov(c, sigma * sigma / unit.p_inf()(0, 0));
}

GaussMarkov GaussMarkov::resonant2(double freq_hz, double damping, double sigma) {
  if (!(freq_hz > 0.0) || !(damping > 0.0) || !(sigma >= 0.0))
    throw Error("GaussMarkov: resonance needs frequency > 0, damping > 0, sigma >= 0");
  const double w = 2.0 * units::kPi * freq_hz;
  VecN c(2);
  c << w * w, 2.0 * damping * w;
  const GaussMarkov unit(c, 1.0);
  return GaussMarkov(c, sigma * sigma / unit.p_inf()(0, 0));
}

GaussMarkov GaussMarkov::resonant3_accel(double freq_hz, double damping, double sigma_acc) {
  if (!(freq_hz > 0.0) || !(damping > 0.0) || !(sigma_acc >= 0.0))
    throw Error("GaussMarkov: resonance needs frequency > 0, damping > 0, sigma >= 0");
  const double w = 2.0 * units::kPi * freq_hz;
  // (s + ω)(s² + 2ξω s + ω²) = s³ + (2ξ + 1)ω s² + (1 + 2ξ)ω² s + ω³
  VecN c(3);
  c << w * w * w, (1.0 + 2.0 * damping) * w * w, (2.0 * damping + 1.0) * w;
  const GaussMarkov unit(c, 1.0);
  return GaussMarkov(c, sigma_acc * sigma_acc / unit.p_inf()(2, 2));
}

double GaussMarkov::variance_above(double corner_hz, int k) const {
  return variance_above_mean(corner_hz, 1, 1.0, k);
}

double GaussMarkov::variance_above_mean(double corner_hz, int mean_samples, double fs_hz, int k) const {
  if (!(corner_hz > 0.0) || !std::isfinite(corner_hz)) throw Error("GaussMarkov: corner frequency must be > 0");
  if (k < 0 || k >= order()) throw Error("GaussMarkov: no state component " + std::to_string(k));
  if (mean_samples < 1 || (mean_samples > 1 && !(fs_hz > 0.0 && std::isfinite(fs_hz))))
    throw Error("GaussMarkov: a mean needs >= 1 samples and a sampling rate > 0");
  // the mean of N samples at fs: |sin(N ω/(2 fs)) / (N sin(ω/(2 fs)))|², 1 for N = 1
  const auto boxcar = [&](double w) {
    if (mean_samples == 1) return 1.0;
    const double x = w / (2.0 * fs_hz), d = static_cast<double>(mean_samples) * std::sin(x);
    if (std::abs(d) < 1e-300) return 1.0;
    const double r = std::sin(static_cast<double>(mean_samples) * x) / d;
    return r * r;
  };
  const int n = order();
  const double wc = 2.0 * units::kPi * corner_hz;
  // companion form with the noise on the last state: x_k = s^k / p(s) w, p(s) = s^n − Σ A(n−1,j) s^j
  const auto integrand = [&](double w) {  // S_k(ω) |H(ω)|², per unit ω
    std::complex<double> p = std::pow(std::complex<double>(0.0, w), n);
    for (int j = 0; j < n; ++j) p -= a_(n - 1, j) * std::pow(std::complex<double>(0.0, w), j);
    const double u4 = std::pow(w / wc, 4);
    const double h = u4 / (1.0 + u4);
    return q_ * std::pow(w, 2 * k) / std::norm(p) * h * h * boxcar(w);
  };
  // ∫ f(ω) dω = ∫ f(e^t) e^t dt on t = ln ω, composite Simpson over 12 decades around the corner
  // and the process's own time scale
  const double scale = std::pow(std::abs(a_(n - 1, 0)), 1.0 / n);
  const double lo = std::log(1e-6 * std::min(wc, scale)), hi = std::log(1e6 * std::max(wc, scale));
  const int steps = 20000;
  const double h = (hi - lo) / steps;
  double sum = 0.0;
  for (int i = 0; i <= steps; ++i) {
    const double t = lo + i * h, w = std::exp(t);
    const double c = (i == 0 || i == steps) ? 1.0 : (i % 2 ? 4.0 : 2.0);
    sum += c * integrand(w) * w;
  }
  return sum * h / 3.0 / units::kPi;
}

double GaussMarkov::autocorrelation(double tau_s) const {
  const Eigen::MatrixXd phi = expm(Eigen::MatrixXd(a_) * std::abs(tau_s));
  return (phi * Eigen::MatrixXd(p_))(0, 0) / p_(0, 0);
}

double GaussMarkov::correlation_time_s() const {
  // Scan in steps of a tenth of the slowest time constant, then bisect.
  const double scale = 1.0 / std::pow(std::abs(a_(order() - 1, 0)), 1.0 / order());
  const double target = std::exp(-1.0);
  double lo = 0.0, step = 0.05 * scale;
  double hi = step;
  while (autocorrelation(hi) > target) {
    lo = hi;
    hi += step;
    if (hi > 1000.0 * scale) throw Error("GaussMarkov: autocorrelation never falls to 1/e");
  }
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (autocorrelation(mid) > target ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

GaussMarkov::Discrete GaussMarkov::discretize(double step_s) const {
  // Van Loan in the scaled state x = D x̃ (see lyapunov): Ã = D⁻¹AD, B̃ = e_n / s^(n−1).
  const auto n = order();
  const double sc = std::pow(std::abs(a_(n - 1, 0)), 1.0 / static_cast<double>(n));
  Eigen::VectorXd dv(n);
  for (Eigen::Index i = 0; i < n; ++i) dv(i) = std::pow(sc, static_cast<double>(i));
  const Eigen::MatrixXd at = dv.cwiseInverse().asDiagonal() * Eigen::MatrixXd(a_) * dv.asDiagonal();
  const double qt = q_ / std::pow(sc, 2.0 * static_cast<double>(n - 1));
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(2 * n, 2 * n);
  m.topLeftCorner(n, n) = -at * step_s;
  m(n - 1, 2 * n - 1) = qt * step_s;  // B̃ q̃ B̃ᵀ
  m.bottomRightCorner(n, n) = at.transpose() * step_s;
  const Eigen::MatrixXd e = expm(m);
  const Eigen::MatrixXd phit = e.bottomRightCorner(n, n).transpose();
  Eigen::MatrixXd qd = phit * e.topRightCorner(n, n);
  qd = 0.5 * (qd + qd.transpose());
  // Q_d is positive definite but badly scaled for small steps (its entries go as T^(2i+1)):
  // factor it through its eigen decomposition, clamping rounding negatives to zero.
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(qd);
  const Eigen::VectorXd ev = es.eigenvalues().cwiseMax(0.0).cwiseSqrt();
  Discrete d;
  d.phi = dv.asDiagonal() * phit * dv.cwiseInverse().asDiagonal();
  d.l = dv.asDiagonal() * es.eigenvectors() * ev.asDiagonal();
  return d;
}

MatN GaussMarkov::stationary_sqrt() const {
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es{Eigen::MatrixXd(p_)};
  return es.eigenvectors() * es.eigenvalues().cwiseMax(0.0).cwiseSqrt().asDiagonal();
}

}  // namespace tadds::core

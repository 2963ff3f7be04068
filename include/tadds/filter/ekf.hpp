#pragma once
// The error-state Kalman filter core: state x, covariance P, propagation with the structure of
// the process model, and the measurement update.
//
// Update (Joseph form, no explicit inverse):
//   ν = z − h(x̂),  S = H P Hᵀ + R  (Cholesky; a non-PD S rejects the update),
//   NIS = νᵀ S⁻¹ ν  → χ² gate (NIS > threshold: rejected and counted),
//   K = P Hᵀ S⁻¹ via the Cholesky solve,  x̂ += K ν,
//   P = (I − K H) P (I − K H)ᵀ + K R Kᵀ,  then P = (P + Pᵀ)/2.
// A gate that rejected `max_consecutive_rejects` updates of one kind in a row lets the next one
// through (counted as forced): a filter that drifted away must not lock itself out for ever.
//
// Covariance health: check_covariance() tests P for finiteness and positive definiteness
// (Cholesky). A failure is repaired (eigenvalues clamped to a floor; a non-finite P is reset to a
// caller-given fallback) and returned as a fault the pipeline turns into a health bit — never an
// exception, never an exit.

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <cstdint>

#include "tadds/filter/layout.hpp"
#include "tadds/filter/process_model.hpp"
#include "tadds/filter/so3.hpp"

namespace tadds::filter {

struct GateConfig {
  double nis_threshold = 1e300;               ///< χ² gate on the NIS (e.g. chi2_quantile(0.9999, 3))
  std::uint32_t max_consecutive_rejects = 0;  ///< 0 = never force; else force the next after this many
};

/// Per measurement kind.
struct UpdateCounters {
  std::uint64_t applied = 0;   ///< updates applied (including forced ones)
  std::uint64_t rejected = 0;  ///< rejected by the gate or by a non-PD S
  std::uint64_t forced = 0;    ///< applied although above the gate (see max_consecutive_rejects)
  std::uint32_t consecutive_rejected = 0;
  double last_nis = 0.0;  ///< NIS of the last update attempted (applied or not)
};

/// Jacobian of the attitude-error reset. Feeding φ̂ back, C̃ ← exp([φ̂×]) C̃, redefines the error:
/// exp([φ×]) = exp([φ'×]) exp([φ̂×]), i.e. φ' = log(exp(φ) exp(−φ̂)) and ∂φ'/∂φ = J_l(φ̂).
/// Skipping it (the usual "P unchanged" shortcut) leaves the φ covariance rotated by ½φ̂ against
/// the relinearised attitude measurement, which fakes information on the φ/ζ split and, with a
/// precise attitude match, makes the filter diverge (docs/filter.md, "Feedback").
inline core::Mat3 attitude_reset_jacobian(const core::Vec3& phi_hat) {
  return so3::left_jacobian(phi_hat);
}

enum class UpdateOutcome { kApplied, kForced, kGated, kSingular };

enum class CovarianceStatus { kOk, kRepaired, kReset };

namespace detail {
/// The repair of check_covariance for a P that is finite but not positive definite (see the
/// header comment): kRepaired, or kReset with p = fallback. Out of line and dynamic-size: it runs
/// rarely, and an eigensolver instantiated per layout in every translation unit was a large part
/// of the filter's compile time.
CovarianceStatus repair_covariance(Eigen::MatrixXd& p, const Eigen::MatrixXd& fallback);
}  // namespace detail

template <class L>
class Ekf {
 public:
  using Vec = StateVec<L>;
  using Cov = StateCov<L>;

  Ekf() : x_(Vec::Zero()), p_(Cov::Identity()) {}

  void reset(const Vec& x, const Cov& p) {
    x_ = x;
    p_ = p;
  }
  const Vec& x() const { return x_; }
  Vec& x() { return x_; }
  const Cov& P() const { return p_; }

  /// P ← Φ P Φᵀ + Q_d with Φ = I except rows 0..5 and the flexure blocks (see process_model.hpp).
  /// Φ = A D with D the flexure blocks' Φ and A the top rows (A's flexure columns are zero, so
  /// A D = Φ).
  void propagate(const DiscreteModel<L>& d) {
    constexpr int N = L::kN;
    constexpr int R = N - kDyn;
    if constexpr (kHasFlex<L>) {
      constexpr int F = kFlexDim<L>;
      if (!d.flex_phi.isIdentity(0.0)) {
        const auto& D = d.flex_phi;
        p_.template middleRows<F>(L::kZetaFlex) = (D * p_.template middleRows<F>(L::kZetaFlex)).eval();
        p_.template middleCols<F>(L::kZetaFlex) = (p_.template middleCols<F>(L::kZetaFlex) * D.transpose()).eval();
        x_.template segment<F>(L::kZetaFlex) = (D * x_.template segment<F>(L::kZetaFlex)).eval();
      }
    }
    if constexpr (kHasLeverFlex<L>) {
      const auto& D = d.lever_flex_phi;
      p_.template middleRows<6>(L::kLeverFlex) = (D * p_.template middleRows<6>(L::kLeverFlex)).eval();
      p_.template middleCols<6>(L::kLeverFlex) = (p_.template middleCols<6>(L::kLeverFlex) * D.transpose()).eval();
      x_.template segment<6>(L::kLeverFlex) = (D * x_.template segment<6>(L::kLeverFlex)).eval();
    }
    const auto& t = d.phi_top;
    const Eigen::Matrix<double, kDyn, N> m = t * p_;  // rows 0..5 of Φ P
    const Eigen::Matrix<double, kDyn, kDyn> tl = m * t.transpose();
    p_.template topLeftCorner<kDyn, kDyn>() = tl;
    p_.template topRightCorner<kDyn, R>() = m.template rightCols<R>();
    p_.template bottomLeftCorner<R, kDyn>() = m.template rightCols<R>().transpose();
    p_ += d.qd;
    x_.template head<kDyn>() = t * x_;
  }

  /// One measurement update with innovation ν = z − h(x̂).
  template <int M>
  UpdateOutcome update(const Eigen::Matrix<double, M, 1>& nu, const MeasJac<L, M>& H,
                       const Eigen::Matrix<double, M, M>& R, const GateConfig& gate, UpdateCounters& c) {
    const Eigen::Matrix<double, L::kN, M> pht = p_ * H.transpose();
    const Eigen::Matrix<double, M, M> s = H * pht + R;
    const Eigen::LLT<Eigen::Matrix<double, M, M>> llt(s);
    if (llt.info() != Eigen::Success || !nu.allFinite()) {
      ++c.rejected;
      ++c.consecutive_rejected;
      return UpdateOutcome::kSingular;
    }
    const Eigen::Matrix<double, M, 1> w = llt.matrixL().solve(nu);
    c.last_nis = w.squaredNorm();
    bool forced = false;
    if (!(c.last_nis <= gate.nis_threshold)) {
      if (gate.max_consecutive_rejects == 0 || c.consecutive_rejected < gate.max_consecutive_rejects) {
        ++c.rejected;
        ++c.consecutive_rejected;
        return UpdateOutcome::kGated;
      }
      forced = true;
      ++c.forced;
    }
    const Eigen::Matrix<double, L::kN, M> k = llt.solve(pht.transpose()).transpose();
    x_.noalias() += k * nu;
    Cov ikh = -k * H;
    ikh.diagonal().array() += 1.0;
    Cov p = ikh * p_ * ikh.transpose();
    p.noalias() += k * R * k.transpose();
    p_ = 0.5 * (p + p.transpose());
    ++c.applied;
    c.consecutive_rejected = 0;
    return forced ? UpdateOutcome::kForced : UpdateOutcome::kApplied;
  }

  /// Error reset of one 3-block after feedback: e_new = G e_old for that block, so
  /// P ← T P Tᵀ with T = I except T[block] = G (e.g. G = J_l(φ̂) for an attitude reset, see
  /// attitude_reset_jacobian). x is not touched (the caller zeroes what it fed back).
  void transform_block(int offset, const core::Mat3& G) {
    p_.template middleRows<3>(offset) = (G * p_.template middleRows<3>(offset)).eval();
    p_.template middleCols<3>(offset) = (p_.template middleCols<3>(offset) * G.transpose()).eval();
    p_ = (0.5 * (p_ + p_.transpose())).eval();
  }

  /// State `i` starts afresh as a new one, independent of the others: x_i = 0, its row and column
  /// of P zero but for P_ii = `var`.
  void restart_state(int i, double var) {
    x_(i) = 0.0;
    p_.row(i).setZero();
    p_.col(i).setZero();
    p_(i, i) = var;
  }

  /// Adds a symmetric 3×3 process noise `q` to the diagonal block of P at `offset`.
  void add_noise(int offset, const core::Mat3& q) {
    p_.template block<3, 3>(offset, offset) += 0.5 * (q + q.transpose());
  }

  /// Adds a symmetric kDyn×kDyn covariance to the (δV, φ) block of P (rows/columns 0..kDyn-1).
  void add_noise_dyn(const Eigen::Matrix<double, kDyn, kDyn>& q) {
    p_.template topLeftCorner<kDyn, kDyn>() += 0.5 * (q + q.transpose());
  }

  /// Finite and positive definite? Repairs P if not (see the header comment).
  CovarianceStatus check_covariance(const Cov& fallback) {
    if (!p_.allFinite()) {
      p_ = fallback;
      return CovarianceStatus::kReset;
    }
    if (Eigen::LLT<Cov>(p_).info() == Eigen::Success) return CovarianceStatus::kOk;
    Eigen::MatrixXd p = p_;
    const CovarianceStatus status = detail::repair_covariance(p, fallback);
    p_ = p;
    return status;
  }

 private:
  Vec x_;
  Cov p_;
};

}  // namespace tadds::filter

#include "tadds/filter/ekf.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>

namespace tadds::filter::detail {

CovarianceStatus repair_covariance(Eigen::MatrixXd& p, const Eigen::MatrixXd& fallback) {
  // In correlation space (the states span ~10 orders of magnitude): a non-positive variance takes
  // the fallback's; correlation eigenvalues are clamped to kMinCorrEig.
  constexpr double kMinCorrEig = 1e-9;
  const Eigen::Index n = p.rows();
  Eigen::VectorXd sd(n);
  for (Eigen::Index i = 0; i < n; ++i) sd(i) = std::sqrt(p(i, i) > 0.0 ? p(i, i) : fallback(i, i));
  const Eigen::VectorXd inv = sd.cwiseInverse();
  Eigen::MatrixXd corr = inv.asDiagonal() * p * inv.asDiagonal();
  corr.diagonal().setOnes();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(corr);
  if (es.info() != Eigen::Success) {
    p = fallback;
    return CovarianceStatus::kReset;
  }
  const Eigen::VectorXd ev = es.eigenvalues().cwiseMax(kMinCorrEig);
  corr = es.eigenvectors() * ev.asDiagonal() * es.eigenvectors().transpose();
  p = sd.asDiagonal() * corr * sd.asDiagonal();
  p = (0.5 * (p + p.transpose())).eval();
  if (Eigen::LLT<Eigen::MatrixXd>(p).info() != Eigen::Success) {
    p = fallback;
    return CovarianceStatus::kReset;
  }
  return CovarianceStatus::kRepaired;
}

}  // namespace tadds::filter::detail

#pragma once
// One Gaussian innovation y with its covariance S = H P H^T + R, factored
// once: the gate reads its NIS, the update reuses the factor. Shared by the
// augmented EKF's updates and the ball tracker (internal to this library).
#include "slat/perception/localization/augmented_ekf.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include <cmath>
#include <limits>

namespace slat::perception::localization {

template <int M>
struct SolvedInnovation {
  using Vector = Eigen::Matrix<double, M, 1>;
  using Matrix = Eigen::Matrix<double, M, M>;

  Eigen::LLT<Matrix> llt;
  Vector Sinv_y = Vector::Zero();  ///< S^-1 y
  Innovation innovation;           ///< NIS infinite when S is not positive definite

  SolvedInnovation(const Matrix& S, const Vector& y, const Matrix& R) : llt(S) {
    innovation.dof = M;
    if (!solved()) {
      innovation.nis = std::numeric_limits<double>::infinity();
      return;
    }
    Sinv_y = llt.solve(y);
    innovation.nis = y.dot(Sinv_y);
    innovation.log_det_ratio = std::log(S.determinant() / R.determinant());
  }
  bool solved() const { return llt.info() == Eigen::Success; }
};

}  // namespace slat::perception::localization

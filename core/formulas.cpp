// The general double diagonalization (26)-(28); the scalar formulas are inline in formulas.hpp.
#include "core/formulas.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

namespace sca::core {

bool doubleDiagonalizationDamping(const Eigen::Ref<const Eigen::MatrixXd>& M,
                                  const Eigen::Ref<const Eigen::MatrixXd>& K,
                                  const Eigen::Ref<const Eigen::VectorXd>& zeta,
                                  Eigen::Ref<Eigen::MatrixXd> D) {
  D.setZero();
  const Eigen::Index n = M.rows();
  if (M.cols() != n || K.rows() != n || K.cols() != n || zeta.size() != n || D.rows() != n ||
      D.cols() != n)
    return false;
  if (!M.allFinite() || !K.allFinite() || !zeta.allFinite()) return false;
  // M = L L^T; the generalized problem K v = lambda M v becomes A u = lambda u with
  // A = L^-1 K L^-T symmetric, u = L^T v.
  const Eigen::LLT<Eigen::MatrixXd> llt(M);
  if (llt.info() != Eigen::Success) return false;
  const Eigen::MatrixXd L = llt.matrixL();
  Eigen::MatrixXd A = L.triangularView<Eigen::Lower>().solve(K);
  A = L.triangularView<Eigen::Lower>().solve(A.transpose()).eval();
  A = 0.5 * (A + A.transpose()).eval();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(A);  // ascending eigenvalues
  if (eig.info() != Eigen::Success) return false;
  // Q = V^T L^T: M = Q^T Q, K = Q^T diag(lambda) Q; D = Q^T diag(2 zeta sqrt(lambda)) Q.
  const Eigen::MatrixXd LV = L * eig.eigenvectors();
  // Eigenvalues within round-off of zero (|lambda| <= 64 eps lambda_max, which covers the slightly
  // negative lambda_1 of a semi-definite K) count as exactly 0: sqrt() would otherwise turn
  // eps-sized noise into damping of order sqrt(eps).
  const double lambda_max = eig.eigenvalues().cwiseAbs().maxCoeff();
  const double zero_tol = 64.0 * std::numeric_limits<double>::epsilon() * lambda_max;
  Eigen::VectorXd modal(n);
  for (Eigen::Index k = 0; k < n; ++k) {
    const double lambda = eig.eigenvalues()(k);
    modal(k) = lambda > zero_tol ? 2.0 * zeta(k) * std::sqrt(lambda) : 0.0;
  }
  D = LV * modal.asDiagonal() * LV.transpose();
  return D.allFinite();
}

}  // namespace sca::core

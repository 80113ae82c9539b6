// The exact discrete equivalent of a linear system driven by white noise, x' = A x + w with w of
// intensity Qc, over a step dt (Van Loan, 1978): exp([[-A, Qc], [0, A^T]] dt) holds F^-1 Q above
// and F^T below, so that x(t + dt) = F x(t) + a noise of covariance Q.
#pragma once

#include <Eigen/Core>
#include <unsupported/Eigen/MatrixFunctions>

namespace shipland::core {

template <int N>
void DiscretiseLti(const Eigen::Matrix<double, N, N>& A, const Eigen::Matrix<double, N, N>& Qc,
                   double dt, Eigen::Matrix<double, N, N>& F, Eigen::Matrix<double, N, N>& Q) {
  Eigen::Matrix<double, 2 * N, 2 * N> M = Eigen::Matrix<double, 2 * N, 2 * N>::Zero();
  M.template block<N, N>(0, 0) = -A;
  M.template block<N, N>(0, N) = Qc;
  M.template block<N, N>(N, N) = A.transpose();
  const Eigen::Matrix<double, 2 * N, 2 * N> E = (M * dt).exp();
  F = E.template block<N, N>(N, N).transpose();
  Q = F * E.template block<N, N>(0, N);
  Q = 0.5 * (Q + Q.transpose());
}

}  // namespace shipland::core

/// \file inertial_parameters.cpp
/// π → log-Cholesky θ (the inverse map of Rucker & Wensing 2022).

#include "pkm/ident/inertial_parameters.hpp"

#include <Eigen/Cholesky>

namespace pkm::ident {

Eigen::Matrix4d pseudo_inertia(const double* pi) {
  Mat3<double> I_O;
  I_O << pi[4], pi[7], pi[8], pi[7], pi[5], pi[9], pi[8], pi[9], pi[6];
  Eigen::Matrix4d J;
  // J = [[½ tr(I) 1 − I, h], [hᵀ, m]] (Wensing, Kim & Slotine 2018 eq. (7)).
  J.topLeftCorner<3, 3>() = 0.5 * I_O.trace() * Mat3<double>::Identity() - I_O;
  J.block<3, 1>(0, 3) = Vec3<double>(pi[1], pi[2], pi[3]);
  J.block<1, 3>(3, 0) = Vec3<double>(pi[1], pi[2], pi[3]).transpose();
  J(3, 3) = pi[0];
  return J;
}

bool log_cholesky_from_standard(const double* pi, double* theta) {
  // J = U Uᵀ with U upper triangular: reverse the order, take the ordinary
  // Cholesky factor L of P J P, and U = P L P.
  const Eigen::Matrix4d J = pseudo_inertia(pi);
  const Eigen::Matrix4d Jr = J.reverse();
  const Eigen::LLT<Eigen::Matrix4d> llt(Jr);
  if (llt.info() != Eigen::Success) return false;
  const Eigen::Matrix4d L = llt.matrixL();
  const Eigen::Matrix4d U = L.reverse();
  if (!(U(3, 3) > 0) || !(U(0, 0) > 0) || !(U(1, 1) > 0) || !(U(2, 2) > 0)) return false;
  const double ea = U(3, 3);
  theta[0] = std::log(ea);
  theta[1] = std::log(U(0, 0) / ea);
  theta[2] = std::log(U(1, 1) / ea);
  theta[3] = std::log(U(2, 2) / ea);
  theta[4] = U(0, 1) / ea;
  theta[5] = U(1, 2) / ea;
  theta[6] = U(0, 2) / ea;
  theta[7] = U(0, 3) / ea;
  theta[8] = U(1, 3) / ea;
  theta[9] = U(2, 3) / ea;
  return true;
}

}  // namespace pkm::ident

#include "stability/input_loop.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <cmath>
#include <vector>

namespace ofc::stability {

DiscreteLoop from_plant_input(const InputSensitivity& in) {
  DiscreteLoop L;
  L.A = in.A;
  L.B = in.B;
  L.C = -in.C;  // the controller's command is u = c = -(-C x): negative feedback of y = -C x
  L.D = Eigen::MatrixXd::Zero(in.C.rows(), in.B.cols());
  L.T = in.period;
  return L;
}

Eigen::MatrixXcd response(const DiscreteLoop& loop, std::complex<double> z) {
  Eigen::MatrixXcd M = -loop.A.cast<std::complex<double>>();
  M.diagonal().array() += z;
  return loop.C.cast<std::complex<double>>() * M.partialPivLu().solve(loop.B.cast<std::complex<double>>()) +
         loop.D.cast<std::complex<double>>();
}

Eigen::MatrixXcd response_at(const DiscreteLoop& loop, double w) {
  const double theta = w * loop.T;
  const std::complex<double> z = std::abs(theta - M_PI) < 1e-15 * M_PI ? std::complex<double>(-1.0, 0.0) : std::polar(1.0, theta);
  return response(loop, z);
}

std::complex<double> loop_at_a_time(const Eigen::MatrixXcd& L, int i) {
  const int p = static_cast<int>(L.rows());
  if (p == 1) return L(0, 0);
  std::vector<int> o;
  for (int j = 0; j < p; ++j)
    if (j != i) o.push_back(j);
  const int m = p - 1;
  Eigen::MatrixXcd Loo(m, m), Loi(m, 1), Lio(1, m);
  for (int a = 0; a < m; ++a) {
    Loi(a, 0) = L(o[a], i);
    Lio(0, a) = L(i, o[a]);
    for (int b = 0; b < m; ++b) Loo(a, b) = L(o[a], o[b]);
  }
  Loo.diagonal().array() += std::complex<double>(1.0, 0.0);
  return L(i, i) - (Lio * Loo.partialPivLu().solve(Loi))(0, 0);
}

Eigen::MatrixXcd closed_loop_matrix(const DiscreteLoop& loop, const Eigen::MatrixXcd& F) {
  const int p = loop.channels();
  Eigen::MatrixXcd IDF = loop.D.cast<std::complex<double>>() * F;
  IDF.diagonal().array() += std::complex<double>(1.0, 0.0);
  const Eigen::MatrixXcd K = F * IDF.partialPivLu().solve(Eigen::MatrixXcd::Identity(p, p));
  return loop.A.cast<std::complex<double>>() - loop.B.cast<std::complex<double>>() * K * loop.C.cast<std::complex<double>>();
}

double closed_loop_radius(const DiscreteLoop& loop, const Eigen::MatrixXcd& F) {
  const Eigen::VectorXcd ev = Eigen::ComplexEigenSolver<Eigen::MatrixXcd>(closed_loop_matrix(loop, F), false).eigenvalues();
  return ev.cwiseAbs().maxCoeff();
}

double closed_loop_distance(const DiscreteLoop& loop, const Eigen::MatrixXcd& F, std::complex<double> z) {
  const Eigen::VectorXcd ev = Eigen::ComplexEigenSolver<Eigen::MatrixXcd>(closed_loop_matrix(loop, F), false).eigenvalues();
  return (ev.array() - z).abs().minCoeff();
}

}  // namespace ofc::stability

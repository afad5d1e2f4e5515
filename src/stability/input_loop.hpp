#pragma once
/// A discrete loop broken at one point, in state space: the return ratio
///   L(z) = C (zI - A)^-1 B + D   (p x p), the loop closed by u = -y (negative feedback),
/// so that the closed loop is x_k+1 = (A - B (I + D)^-1 C) x_k and a factor F (p x p, possibly
/// complex) inserted at the break point, u = -F y, gives x_k+1 = (A - B F (I + D F)^-1 C) x_k.
/// `from_plant_input` makes it from ofc's sampled loop broken at the plant input
/// (stability::InputSensitivity: L = -C (zI - A)^-1 B); any other discrete state space (a
/// discretised textbook loop, a hand-built model) can be analysed the same way.
#include <Eigen/Core>
#include <complex>

#include "stability/linearisation.hpp"

namespace ofc::stability {

struct DiscreteLoop {
  Eigen::MatrixXd A, B, C, D;
  double T = 0;  ///< [s] sampling period
  int channels() const { return static_cast<int>(B.cols()); }
  int states() const { return static_cast<int>(A.rows()); }
};

/// L(z) = -C (zI - A)^-1 B of the loop broken at the plant input.
DiscreteLoop from_plant_input(const InputSensitivity& in);

/// L(z) at z (any complex z that is not an eigenvalue of A).
Eigen::MatrixXcd response(const DiscreteLoop& loop, std::complex<double> z);

/// L at z = e^{j w T}; w = pi / T gives z = -1 exactly (L real there).
Eigen::MatrixXcd response_at(const DiscreteLoop& loop, double w);

/// Channel i broken, the others closed: the scalar return ratio
///   L_i = L_ii - L_i,-i (I + L_-i,-i)^-1 L_-i,i   from the full L at one frequency.
std::complex<double> loop_at_a_time(const Eigen::MatrixXcd& L, int i);

/// Closed-loop state matrix with the factor F at the break point (F = I: the nominal loop).
Eigen::MatrixXcd closed_loop_matrix(const DiscreteLoop& loop, const Eigen::MatrixXcd& F);

/// Spectral radius of the closed loop with the factor F.
double closed_loop_radius(const DiscreteLoop& loop, const Eigen::MatrixXcd& F);

/// The smallest distance from an eigenvalue of the closed loop with F to the point z.
double closed_loop_distance(const DiscreteLoop& loop, const Eigen::MatrixXcd& F, std::complex<double> z);

}  // namespace ofc::stability

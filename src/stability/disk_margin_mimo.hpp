#pragma once
/// The disk margin of all channels at once (docs/reference/loop.md): every channel i of the
/// plant input takes its own factor (1 + (1 - sigma)/2 delta_i) / (1 - (1 + sigma)/2 delta_i),
/// |delta_i| < alpha, simultaneously. The loop stays stable for all of them iff
/// alpha <= 1 / sup_w mu(M(w)),  M = S + (sigma - 1)/2 I,  S = (I + L)^-1,
/// mu for diagonal complex Delta (det(I - M Delta) = 0 with Delta = diag(delta_i)). mu is
/// bracketed at each frequency:
///  - upper bound: inf over positive diagonal D of sigma_max(D M D^-1) (convex in log D; BFGS on
///    log D with the exact gradient sigma (|u_i|^2 - |v_i|^2), u, v the top singular vectors);
///  - lower bound: max over diagonal unitary U of rho(M U) (a local ascent started from the
///    phases of the D-scaling's singular vectors, where the two bounds meet when the optimum is
///    smooth): M U x = lambda x gives the perturbation Delta = U / lambda with det(I - M Delta) = 0,
///    |delta_i| = 1 / |lambda|, hence alpha_upper = 1 / |lambda|.
/// The perturbation is checked by inserting its factors into the linear loop: the closed loop
/// then has an eigenvalue at e^{j w T} (closed_loop_distance, returned).
/// The supremum over w is taken on the grid with the three largest local maxima refined by
/// golden-section search: alpha_lower is guaranteed only as far as the grid resolves the peak.
#include <Eigen/Core>
#include <vector>

#include "stability/input_loop.hpp"
#include "stability/loop_margins.hpp"

namespace ofc::stability {

/// The D-scaling upper bound of mu(M); `log_d` is the start and receives the optimum.
double mu_upper_bound(const Eigen::MatrixXcd& M, Eigen::VectorXd& log_d);

/// The lower bound rho(M U) and the perturbation Delta (diagonal) with det(I - M Delta) = 0.
double mu_lower_bound(const Eigen::MatrixXcd& M, const Eigen::VectorXd& log_d, Eigen::VectorXcd& delta);

struct AllChannelsDisk {
  double alpha_lower = 0;                ///< 1 / max_w mu_upper: every simultaneous perturbation below is stable
  double alpha_upper = 0;                ///< 1 / mu_lower at `frequency`: a destabilising perturbation of this size exists
  double frequency = 0;                  ///< [rad/s] of the peak
  Eigen::VectorXcd delta;                ///< the destabilising perturbation (|delta_i| = alpha_upper)
  Eigen::VectorXcd factor;               ///< its loop factors at the plant input
  double check_distance = 0;             ///< |eigenvalue - e^{j w T}| of the loop with `factor` inserted
  DiskGeometry disk;                     ///< of alpha_lower
  std::vector<double> mu_upper_on_grid;  ///< per grid frequency (for the csv)
};

AllChannelsDisk all_channels_disk(const DiscreteLoop& loop, const std::vector<double>& grid, double skew);

/// M(w) = (I + L)^-1 + (sigma - 1)/2 I from L at one frequency.
Eigen::MatrixXcd disk_matrix(const Eigen::MatrixXcd& L, double skew);

}  // namespace ofc::stability

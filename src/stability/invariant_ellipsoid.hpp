#pragma once
/// An invariant, attractive ellipsoid {x' P x <= 1} of x_k+1 = A x_k + B w_k for every w in the
/// box |w_i| <= wbar_i, and the bound it gives on outputs y = E_j x: sqrt(E_j P^-1 E_j')
/// (docs/reference/certify.md; beyond the paper).
///
/// The Stein-equation variant, not the S-procedure SDP: for a shape parameter alpha in
/// (rho(A)^2, 1), P0 solves the Stein equation P0 = A' P0 A / alpha + Q (Q = sum_j E_j' E_j / b_j^2
/// + delta I, the outputs weighted by their l1 bounds b_j, delta = 1e-6 tr(.)/d keeping P0
/// definite); then, measured in the norm of P0 (never assumed from alpha):
///   gamma = ||A||_P0 = ||L' A L^-T||_2 (P0 = L L'),  beta = max over the box of ||B w||_P0
///   (exactly, over its 2^m vertices, for m <= 12 channels; by the triangle inequality
///   sum_i wbar_i ||B_i||_P0 above that),
/// and ||x_k+1||_P0 <= gamma ||x_k||_P0 + beta, so {||x||_P0 <= r}, r = beta / (1 - gamma), is
/// invariant and attracts every state geometrically (gamma^k): P = P0 / r^2. alpha is chosen by a
/// scalar search (a log grid refined by golden section) minimising max_j bound_j / b_j.
/// Why not the SDP (CSDP, libsdp-dev): the S-procedure gives a tighter ellipsoid but needs a
/// solver whose result must itself be verified (feasibility to a tolerance); here every number is
/// a Stein solve, an SVD and a vertex maximum, deterministic, verified by construction, and the
/// cost stays O(d^3) per trial (d up to ~60 for two bodies with an observer and a delay).
#include <Eigen/Core>
#include <vector>

namespace ofc::stability {

struct InvariantEllipsoid {
  Eigen::MatrixXd P;           ///< {x' P x <= 1} invariant for the box
  double gamma = 1;            ///< ||A||_P (the same in P0's norm): the contraction per sample
  double beta = 0;             ///< max ||B w||_P over the box (= 1 - gamma)
  double alpha = 0;            ///< the shape parameter chosen
  bool exact_vertices = true;  ///< beta from all the box's vertices (else the triangle inequality)
  std::vector<double> bounds;  ///< sqrt(E_j P^-1 E_j') per row j of E
};

/// `l1` the l1 bounds of the rows of E (weights; a zero bound weighs as the smallest positive one).
/// Throws std::domain_error when the spectral radius of A is not below 1.
InvariantEllipsoid invariant_ellipsoid(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& E,
                                       const Eigen::VectorXd& wbar, const std::vector<double>& l1);

/// The member of the family for a given weight Q and alpha, scaled so that {x'Px <= 1} is
/// invariant (no output bounds); gamma >= 1 (P empty) when this alpha does not contract.
InvariantEllipsoid stein_ellipsoid(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::VectorXd& wbar,
                                   const Eigen::MatrixXd& Q, double alpha);

/// max over the vertices of the box of ||B w||_P (or the triangle bound for more than 12 channels).
double box_image_norm(const Eigen::MatrixXd& P, const Eigen::MatrixXd& B, const Eigen::VectorXd& wbar, bool* exact = nullptr);

/// ||A||_P.
double induced_norm(const Eigen::MatrixXd& P, const Eigen::MatrixXd& A);

}  // namespace ofc::stability

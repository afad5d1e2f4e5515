#pragma once
/// The noise-free fixed point of the one-sample map at rest after the motion, and the linear map
/// of the measurement error about it (docs/reference/certify.md; beyond the paper).
///
/// Fixed point: w* with F(w*, 0) = w*, found by Newton's method on G(w) = local_w(F(w, 0)) (the
/// chart at w), G'(w) = A(w) - I, from OneSampleMap::nominal_rest(). With an exact model w* is
/// the desired state at rest; with model error (inertia, friction, gravity the controller does
/// not know) the loop settles elsewhere, and `offset` says how far.
/// Linear map at w*, by central differences of F (step h in every chart coordinate and every
/// measurement channel):  x_k+1 = A x_k + B m_k,  e_k = e* + E x_k,
/// x the chart coordinates about w*, m the measurement error, e the logged errors (x~_d, eps~_d
/// of each body, e_e) and Z = d zeta / dx (33) for radii.
#include <Eigen/Core>
#include <functional>
#include <vector>

#include "stability/one_sample_map.hpp"

namespace ofc::stability {

struct FixedPointOptions {
  double h = 1e-6;           ///< central-difference step
  int max_iterations = 12;   ///< Newton
  double tolerance = 1e-11;  ///< on ||G(w*)|| (chart units)
};

struct SampledLinearModel {
  std::vector<double> w;                                      ///< the fixed point w*
  double residual = 0;                                        ///< ||F(w*, 0) - w*|| in the chart
  int iterations = 0;                                         ///< Newton steps taken
  Eigen::MatrixXd A, B;                                       ///< x_k+1 = A x_k + B m_k
  Eigen::MatrixXd E;                                          ///< rows: x~_d (n), eps~_d (3 l), e_e (p or 0)
  Eigen::VectorXd e;                                          ///< the errors at w*: the offset from the desired state at rest
  Eigen::MatrixXd Z;                                          ///< d zeta / dx
  double spectral_radius = 0;                                 ///< of A
  int n_pos = 0, n_att = 0, n_est = 0;                        ///< the row blocks of E
  double offset_pos() const { return e.head(n_pos).norm(); }  ///< ||x~_d*||
  double offset_att() const { return e.segment(n_pos, n_att).norm(); }  ///< ||eps~_d*||
  double offset_est() const { return e.tail(n_est).norm(); }            ///< ||e_e*||
};

/// Newton's method for a fixed point w = F(w) of a map on the states of `chart`, from w0, as
/// above: G(w) = local_w(F(w)), G'(w) ~ A(w) - I with A = dF by central differences (step
/// options.h) in the charts at w and F(w); a step is taken only while it lowers ||G||. Shared by
/// `certify` (below) and by stability::linearise for a law that exists on samples only. Returns
/// where it stopped; the caller judges the residual. F's exceptions pass through.
struct FixedPointSearch {
  std::vector<double> w;  ///< the last accepted point
  double residual = 0;    ///< ||G(w)||
  int iterations = 0;     ///< Newton steps taken
};
using SampleMap = std::function<void(const std::vector<double>& w, std::vector<double>& next)>;
FixedPointSearch find_fixed_point(const detail::Chart& chart, std::vector<double> w0, const SampleMap& F,
                                  const FixedPointOptions& options = {});

/// Throws std::runtime_error when Newton does not reach `tolerance` (no fixed point near the
/// rest, or the integrator fails).
SampledLinearModel linearise_at_fixed_point(OneSampleMap& map, const FixedPointOptions& options = {});

}  // namespace ofc::stability

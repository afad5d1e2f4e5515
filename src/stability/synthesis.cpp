#include "stability/synthesis.hpp"

#include <cmath>
#include <stdexcept>

namespace ofc::stability {

controllers::Gains scaled_gains(const controllers::Gains& base, const std::array<double, 4>& f) {
  controllers::Gains g = base;
  g.Kp *= f[0];
  g.Kv *= f[1];
  g.Lp *= f[2];
  g.Lv *= f[3];
  return g;
}

Synthesis synthesize(const ModelBounds& b, const controllers::Gains& base, double rho, double margin) {
  if (!(rho > 0.0 && rho < 1.0)) throw std::invalid_argument("synthesize: rho must lie in (0, 1)");
  const GainEigenvalues g = gain_eigenvalues(base);
  const double s = std::sqrt(1.0 - rho * rho);
  const double alpha = (1.0 + 2.0 * g.lambda_dM) * rho + b.v_dM;
  const double beta = b.M_M * b.v_dM;
  const double up = 1.0 + margin;
  Synthesis out;
  out.rho = rho;
  auto pick = [&](int i, double smallest) {
    out.minimal[i] = smallest > 0.0;
    out.factor[i] = out.minimal[i] ? smallest * up : 1.0;
  };
  pick(0, beta * g.lambda_dM / (s * g.k_pm));                              // (B11)
  pick(1, (b.C_M * (alpha + rho) + beta * (1.0 + g.lambda_dM)) / g.k_vm);  // (B12)
  const double a = out.factor[0], bb = out.factor[1];
  pick(2, std::max(a * g.k_pM * g.k_pM / (g.k_pm * s), beta * g.lambda_dM) / g.l_pm);  // (B13)
  pick(3, 2.0 / s * (bb * g.k_vM + b.C_M * (alpha + rho)) / g.l_vm);                   // (B14)
  out.gains = scaled_gains(base, out.factor);
  return out;
}

}  // namespace ofc::stability

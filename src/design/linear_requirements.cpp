#include "design/linear_requirements.hpp"

#include <algorithm>
#include <stdexcept>

#include "stability/certificate.hpp"
#include "stability/loop_analysis.hpp"

namespace ofc::design {

namespace {

stability::CoordinateBound::Block block_of(CertificateBlock b) {
  switch (b) {
    case CertificateBlock::position:
      return stability::CoordinateBound::Block::position;
    case CertificateBlock::attitude:
      return stability::CoordinateBound::Block::attitude;
    case CertificateBlock::estimate:
      return stability::CoordinateBound::Block::estimate;
  }
  return stability::CoordinateBound::Block::attitude;
}

const char* block_name(CertificateBlock b) {
  switch (b) {
    case CertificateBlock::position:
      return "position";
    case CertificateBlock::attitude:
      return "attitude";
    case CertificateBlock::estimate:
      return "estimate";
  }
  return "?";
}

}  // namespace

LinearValue disk_margin_value(const Requirement& r, const scenario::Scenario& sc) {
  LinearValue out;
  stability::LoopAnalysisOptions o;  // ofc loop's defaults (2000 frequencies) but the skew
  o.skew = r.skew;
  try {
    const stability::LoopAnalysis a = stability::analyse_loop(sc, o);
    if (!a.stable) {
      out.value = 0.0;  // a loop that is not stable has no margin
      out.reason = a.unstable_reason;
    } else if (r.disk_all_channels) {
      out.value = a.all->alpha_lower;
    } else {
      double m = HUGE_VAL;
      for (const auto& c : a.per_channel) m = std::min(m, c.disk_alpha);
      out.value = m;
    }
  } catch (const std::exception& e) {
    out.reason = e.what();  // no equilibrium or a failed linearisation: no margin can be claimed
  }
  return out;
}

LinearValue certificate_value(const Requirement& r, const scenario::Scenario& sc) {
  LinearValue out;
  stability::CertifyOptions o;
  o.noise_sigmas = r.noise_sigmas;
  o.nonlinear = false;  // the l1 and ellipsoid bounds (`ofc certify --linear-only`): the region is evidence, not proof
  try {
    const stability::Certificate c = stability::certify(sc, o);
    if (!r.certificate_block) {
      out.value = c.model.spectral_radius;
      return out;
    }
    const auto want = block_of(*r.certificate_block);
    std::optional<double> worst;
    for (const auto& b : c.bounds)
      if (b.block == want) worst = std::max(worst.value_or(0.0), b.l1.bound);
    if (!worst) out.reason = std::string("the certificate has no ") + block_name(*r.certificate_block) + " coordinates";
    out.value = worst;
  } catch (const std::exception& e) {
    out.reason = e.what();  // spectral radius >= 1 (std::domain_error) or no fixed point: no certificate
  }
  return out;
}

std::string linear_method(const Requirement& r, std::size_t corners, bool saturation) {
  const std::string over = corners > 1 ? ", worst of " + std::to_string(corners) + " model corners" : std::string();
  if (r.kind == RequirementKind::disk_margin)
    return std::string(r.disk_all_channels ? "ofc loop: all channels at once, 1/sup mu (D-scaling upper bound)"
                                           : "ofc loop: smallest loop-at-a-time alpha") +
           ", linearised at rest" + over;
  std::string m = r.certificate_block ? std::string("ofc certify --linear-only: largest l1 ultimate bound of the ") +
                                            block_name(*r.certificate_block) + " coordinates"
                                      : std::string("ofc certify: spectral radius at the fixed point (< 1: certified)");
  m += over;
  if (saturation) m += "; the actuator's limit is outside the certified map";
  return m;
}

}  // namespace ofc::design

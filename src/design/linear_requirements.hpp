#pragma once
/// The requirements read from a linear analysis of one model corner's designed scenario
/// (docs/reference/design.md): `disk_margin` from `ofc loop`'s analysis (stability/loop_analysis)
/// and `certificate` from `ofc certify`'s (stability/certificate), called as those commands call
/// them, so that a requirement's value is the number the command prints for the same scenario.
///
///  - disk_margin, channels "all": alpha_lower of the all-channel disk margin (1 / sup_w of mu's
///    D-scaling upper bound: every simultaneous perturbation of the channels smaller than it is
///    stable); channels "each": the smallest loop-at-a-time alpha (each channel broken alone, the
///    others closed). An unstable linearised loop has no margin: value 0.
///  - certificate: the certificate exists (the sampled loop's noise-free fixed point found, the
///    spectral radius there below 1): value = that radius, bound 1. With `coordinates`: the largest
///    l1 ultimate bound of that block's coordinates (the deviation from the fixed point that the
///    quantiser's and noise's error box can cause, `ofc certify --linear-only`), bound `max`.
#include <optional>
#include <string>

#include "design/design_spec.hpp"
#include "scenario/spec.hpp"

namespace ofc::design {

struct LinearValue {
  std::optional<double> value;  ///< none: the analysis gives no number (`reason` says why)
  std::string reason;
};

/// `r` (a disk_margin requirement) on one corner's scenario with the candidate's parameters set.
LinearValue disk_margin_value(const Requirement& r, const scenario::Scenario& sc);

/// `r` (a certificate requirement) on one corner's scenario.
LinearValue certificate_value(const Requirement& r, const scenario::Scenario& sc);

/// The method column of these kinds (for the table), given the corners it is the worst of.
std::string linear_method(const Requirement& r, std::size_t corners, bool saturation);

}  // namespace ofc::design

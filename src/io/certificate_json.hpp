#pragma once
/// `ofc certify --json` (docs/reference/certify.md): the certificate of stability/certificate.hpp.
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "stability/certificate.hpp"

namespace ofc::io {

/// {"fixed_point_offset": {"pos", "att", "est"}, "spectral_radius", "wbar": [..], "noise_sigmas",
///  "noise_probability", "ultimate_bound": {"l1": {"pos": [..], "att": [[..], ..], "est": [..],
///  "tail": {...}, "terms": N}, "ellipsoid": {"pos", "att", "est", "gamma", "alpha", "exact_vertices"}},
///  "region": {"level", "radius", "radius_level_one", "method", "points", "lipschitz", "margin",
///  "omega_rho_radius"} or {"error": why}, "lambda", "mu", "outside": [..]} (position keys absent when n = 0).
nlohmann::json certificate_json(const stability::Certificate& c, std::optional<double> omega_rho_radius);

/// The text `write_certificate_json` writes (the module ofc.certify returns it parsed).
std::string certificate_json_text(const std::string& scenario_name, const stability::Certificate& c,
                                  std::optional<double> omega_rho_radius, const std::string& version);
void write_certificate_json(const std::string& path, const std::string& scenario_name, const stability::Certificate& c,
                            std::optional<double> omega_rho_radius, const std::string& version);

}  // namespace ofc::io

#pragma once
/// The whole analysis behind `ofc check`, as one function that `check`, `sweep`, `tune` and the
/// report share: the model bounds, (B11)-(B14) at a rho (or at rho_max), the region estimate
/// (B15)-(B16) and zeta(0), the ways the scenario departs from Theorem 1's assumptions, and the
/// local linearisation about the end of the motion.
#include <optional>
#include <string>
#include <vector>

#include "scenario/assembly.hpp"
#include "stability/bounds.hpp"
#include "stability/conditions.hpp"
#include "stability/linearisation.hpp"
#include "stability/noise_prediction.hpp"

namespace ofc::stability {

/// A departure of the scenario from Theorem 1's assumptions, and what `ofc certify` guarantees of
/// the sampled loop despite it (docs/reference/certify.md), and what not.
struct Departure {
  std::string what;
  std::string certify;
};

struct Analysis {
  ModelBounds bounds;
  GainEigenvalues eig;
  RhoMax rho_max;
  bool rho_given = false;
  Conditions conditions;  ///< at the asked rho, else at rho_max (or rho -> 0+ when none exists)
  Region region;
  double initial_norm = 0;
  std::vector<Departure> departures;  ///< what of Theorem 1's assumptions this scenario breaks
  std::optional<Linearisation> lin;
  std::string lin_error;                      ///< why there is no linearisation
  std::optional<NoisePrediction> prediction;  ///< sampled data with a sensor, locally stable
  std::string prediction_error;               ///< why there is no prediction (empty: none was asked)
  bool ok() const { return rho_given ? conditions.all_hold() : rho_max.exists; }
  bool inside() const { return conditions.all_hold() && initial_norm < region.radius; }
};

struct AnalysisOptions {
  std::optional<double> rho;    ///< check at this rho; default: the largest admissible one
  bool linearise = true;        ///< also linearise the loop (the costly part)
  bool predict_motion = false;  ///< also the noise prediction along the run (costlier still: `check` only)
};

/// Theorem 1's conditions need the output-feedback controller: throws InputError naming
/// `controller.type` otherwise.
Analysis analyse(const scenario::Scenario& scenario, const AnalysisOptions& options = {});

/// The same from an assembled problem and instance; `bounds` when already known for this
/// problem (they do not depend on gains), so a campaign computes them once.
Analysis analyse(const scenario::Scenario& scenario, const scenario::Problem& problem, const scenario::Instance& instance,
                 const AnalysisOptions& options, const ModelBounds* bounds = nullptr);

/// (B11)-(B14) only: rho_max and the binding inequality for gains on known bounds (cheap).
RhoMax verdict(const ModelBounds& bounds, const controllers::Gains& gains);

/// Plant coordinates at t = 0 of an instance, quaternions normalised.
std::vector<double> initial_coordinates(const scenario::Problem& problem, const scenario::Instance& instance);

}  // namespace ofc::stability

#include "stability/analysis.hpp"
#include "io/number_text.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace ofc::stability {

namespace {

std::string num(double v) { return io::significant(v, 6); }

std::vector<Departure> departures(const scenario::Scenario& sc) {
  std::vector<Departure> d;
  const bool certifiable = sc.period > 0 && sc.sensor.present;  // what `ofc certify` needs
  const std::string at_rest = "certified at rest by `ofc certify` (not the motion before it): ";
  if (sc.period > 0)
    d.push_back({"sampled data (T = " + num(sc.period) + " s)",
                 certifiable ? at_rest + "its map is the sampled loop's own one-sample map"
                             : "not certified: `ofc certify` needs a sensor block (the error it bounds is the sensor's); `ofc "
                               "loop` gives the sampled loop's margins"});
  if (sc.sensor.present)
    d.push_back({"sensor noise / quantisation",
                 certifiable ? at_rest + "the quantiser's error always; the noise only up to K sigma per sample and channel, "
                                         "with probability erf(K / sqrt 2) each (0.9999367 for K = 4), not beyond"
                             : "not certified: a continuous-time scenario"});
  if (sc.controller_model)
    d.push_back(
        {"a controller model that differs from the plant",
         certifiable
             ? at_rest + "the fixed point the wrong model rests at is found, its offset reported and the bounds taken about it"
             : "not certified (needs sampled data with a sensor)"});
  const auto& cm = sc.controller_model;
  if (sc.manipulator() && sc.system.friction.any() && !(cm && cm->friction.any()))
    d.push_back({"plant friction the controller does not model",
                 certifiable ? at_rest + "in the map (the plant as simulate integrates it), so in the fixed point's offset"
                             : "not certified (needs sampled data with a sensor)"});
  if (sc.actuator.given) {
    bool saturates = false;
    for (double v : sc.actuator.limit) saturates = saturates || std::isfinite(v);
    for (double v : sc.actuator.rate_limit) saturates = saturates || std::isfinite(v);
    std::string c = !certifiable ? "not certified (needs sampled data with a sensor)"
                                 : at_rest + "the delay and the gain (the commands in flight are in the map)";
    if (saturates) c += "; NOT the limit or rate limit: the certificate assumes no channel saturates";
    d.push_back({"an actuator (limit, rate limit or delay) between the command and the plant", c});
  }
  return d;
}

}  // namespace

std::vector<double> initial_coordinates(const scenario::Problem& p, const scenario::Instance& in) {
  std::vector<double> y0(in.s0.data(), in.s0.data() + p.plant->coordinate_count());
  p.plant->normalise(y0.data());
  return y0;
}

RhoMax verdict(const ModelBounds& bounds, const controllers::Gains& gains) {
  return largest_rho(bounds, gain_eigenvalues(gains));
}

Analysis analyse(const scenario::Scenario& sc, const scenario::Problem& p, const scenario::Instance& in,
                 const AnalysisOptions& opt, const ModelBounds* known) {
  if (!in.controller.output_feedback)
    throw InputError(
        sc.file, "controller.type",
        "expected \"output_feedback\": (B11)-(B14) are conditions on the output-feedback controller and its observer (24)");
  Analysis a;
  const std::vector<double> y0 = initial_coordinates(p, in);
  a.bounds = known ? *known : model_bounds(*p.model, *p.motion, y0.data());
  a.eig = gain_eigenvalues(in.gains);
  a.rho_max = largest_rho(a.bounds, a.eig);
  a.rho_given = opt.rho.has_value();
  // Without a rho: the largest admissible one, or the limit rho -> 0+ when none is.
  const double at = opt.rho ? *opt.rho : a.rho_max.rho;
  a.conditions = evaluate_conditions(a.bounds, a.eig, at);
  a.region = region_of_attraction(a.bounds, a.eig, at);
  scenario::Setup setup = scenario::make_setup(p, in);
  a.initial_norm = initial_norm(setup);
  a.departures = departures(sc);
  if (opt.linearise) {
    try {
      MeasurementSensitivity model;
      const bool actuated = setup.options.actuator.has_value();
      const bool predicts = sc.period > 0 && setup.sensor && !actuated;
      a.lin = linearise(setup, {}, predicts ? &model : nullptr);
      if (sc.period > 0 && setup.sensor && actuated)
        a.prediction_error = "not computed with an actuator block (the noise model has no commands in flight)";
      if (predicts) try {
          a.prediction = predict_noise(setup, *a.lin, model, opt.predict_motion);
        } catch (const std::exception& e) {
          a.prediction_error = e.what();
        }
    } catch (const std::runtime_error& e) {
      a.lin_error = e.what();
    }
  }
  return a;
}

Analysis analyse(const scenario::Scenario& sc, const AnalysisOptions& opt) {
  if (!sc.output_feedback())
    throw InputError(
        sc.file, "controller.type",
        "expected \"output_feedback\": (B11)-(B14) are conditions on the output-feedback controller and its observer (24)");
  const scenario::Problem p = scenario::build_problem(sc);
  return analyse(sc, p, scenario::build_instance(sc, p), opt);
}

}  // namespace ofc::stability

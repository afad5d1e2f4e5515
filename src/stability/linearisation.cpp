#include "stability/linearisation.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "controllers/output_feedback.hpp"
#include "stability/bounds.hpp"
#include "stability/chart.hpp"
#include "stability/fixed_point.hpp"

namespace ofc::stability {

using detail::Chart;
using detail::jacobian;

namespace {

std::vector<std::complex<double>> sorted_eigenvalues(const Eigen::MatrixXd& A, bool by_modulus) {
  const Eigen::VectorXcd ev = Eigen::EigenSolver<Eigen::MatrixXd>(A, false).eigenvalues();
  std::vector<std::complex<double>> v(ev.data(), ev.data() + ev.size());
  std::sort(v.begin(), v.end(),
            [by_modulus](const auto& a, const auto& b) { return by_modulus ? std::abs(a) > std::abs(b) : a.real() > b.real(); });
  return v;
}

/// InputSensitivity (linearisation.hpp) about the equilibrium w_eq: the one-sample map with the
/// plant's input u in place of the controller's command, differentiated as Phi is.
void fill_input_sensitivity(simulation::ClosedLoop& loop, double t, double T, double d, const double* gain,
                            const simulation::IntegratorOptions& integ, const std::vector<double>& w_eq, int ns,
                            const std::vector<int>& quaternions, double h, InputSensitivity& in) {
  const systems::MechanicalSystem& plant = *loop.plant;
  const int na = plant.actuator_count(), nw = static_cast<int>(w_eq.size());
  const long nb = simulation::commands_in_flight(T, d);
  std::vector<double> c_eq(na);
  simulation::sample_command(loop, t, T, w_eq.data(), w_eq.data() + ns, c_eq.data());
  for (int j = 0; j < na; ++j) c_eq[j] *= gain ? gain[j] : 1.0;  // the plant input: the command after the gain
  std::vector<double> wa(w_eq);
  for (long b = 0; b < nb; ++b) wa.insert(wa.end(), c_eq.begin(), c_eq.end());
  const Chart augmented(static_cast<int>(wa.size()), quaternions);
  const int nx = augmented.dim();
  auto F = [&](const std::vector<double>& w, const double* u) {
    std::vector<double> next = w;
    double c[kMaxP];
    simulation::delayed_sample_step(loop, t, T, d, integ, next.data(), next.data() + ns, next.data() + nw, u, c);
    for (int j = 0; j < na; ++j) c[j] *= gain ? gain[j] : 1.0;
    Eigen::VectorXd out(nx + na);
    out << augmented.local(wa.data(), next.data()), Eigen::Map<const Eigen::VectorXd>(c, na);
    return out;
  };
  const Eigen::MatrixXd J_x = jacobian(augmented, wa, h, [&](const std::vector<double>& w) { return F(w, c_eq.data()); });
  const Eigen::MatrixXd J_u = jacobian(Chart(na, {}), c_eq, h, [&](const std::vector<double>& u) { return F(wa, u.data()); });
  in.A = J_x.topRows(nx);
  in.C = J_x.bottomRows(na);
  in.B = J_u.topRows(nx);
  in.c_eq = Eigen::Map<const Eigen::VectorXd>(c_eq.data(), na);
  std::vector<int> plant_q;
  for (int q : quaternions)
    if (q < ns) plant_q.push_back(q);
  const Chart plant_chart(ns, plant_q);
  in.plant_dim = plant_chart.dim();
  in.loop_dim = nx - static_cast<int>(nb) * na;
  in.in_flight = static_cast<int>(nb);
  in.delay = d;
  in.period = T;
  // The plant alone in continuous time, with the command held at c_eq (the chart rate as in `f`).
  const std::vector<double> s_eq(w_eq.begin(), w_eq.begin() + ns);
  std::vector<double> s_dot(ns);
  auto rate = [&](const std::vector<double>& s, const double* c) {
    plant.rhs(t, s.data(), c, s_dot.data());
    return plant_chart.rate(s_eq.data(), s_dot.data());
  };
  in.Ap = jacobian(plant_chart, s_eq, h, [&](const std::vector<double>& s) { return rate(s, c_eq.data()); });
  in.Bp = jacobian(Chart(na, {}), c_eq, h, [&](const std::vector<double>& c) { return rate(s_eq, c.data()); });
}

}  // namespace

Eigen::VectorXd logged_errors(const systems::MechanicalSystem& plant, const controllers::Observer* of, int ns,
                              const systems::Configuration& X_d, const double* w) {
  const systems::Layout L = plant.layout();
  systems::Configuration X, X_e;
  plant.configuration(w, X);
  for (int i = 0; i < L.l; ++i) X.Q[i] = X.Q[i].in_hemisphere_of(X_d.Q[i]);
  controllers::ErrorTerms e_d, e_e;
  controllers::error_between(X, X_d, L, e_d);
  Eigen::VectorXd e(L.p() + (of ? L.p() : 0));
  e.head(L.p()) = e_d.e;
  if (of) {
    of->estimated_configuration(w + ns, X_e);
    controllers::error_between(X, X_e, L, e_e);
    e.tail(L.p()) = e_e.e;
  }
  return e;
}

Linearisation linearise(scenario::Setup& setup, const LinearisationOptions& opt, MeasurementSensitivity* sens,
                        InputSensitivity* input) {
  const systems::MechanicalSystem& plant = *setup.plant;
  const int nc = plant.coordinate_count(), ns = plant.state_size();
  Linearisation lin;
  lin.t_eq = setup.motion->duration();

  // The end pose in the controller's view, tracked from the initial configuration (one branch).
  double y0[kMaxState];
  for (int j = 0; j < nc; ++j) y0[j] = setup.s0(j);
  plant.normalise(y0);
  const std::vector<double> y_end = coordinates_along_motion(*setup.model, *setup.motion, y0, 51).back();

  // The output-feedback observer starts exact with v_e = 0 whatever the scenario's v_e(0).
  std::unique_ptr<controllers::OutputFeedback> exact_observer;
  controllers::Controller* controller = setup.controller.get();
  std::vector<int> quaternions = plant.quaternion_blocks();
  if (controller->has_observer()) {
    exact_observer = std::make_unique<controllers::OutputFeedback>(*setup.model, *setup.motion, setup.gains);
    controller = exact_observer.get();
    for (int i = 0; i < plant.layout().l; ++i) quaternions.push_back(ns + exact_observer->q_e_offset(i));
  }
  const int nw = ns + controller->state_size();
  std::vector<double> w_eq(nw, 0.0);
  std::copy(y_end.begin(), y_end.end(), w_eq.begin());
  controller->init(lin.t_eq, w_eq.data(), w_eq.data() + ns);

  simulation::ClosedLoop loop{&plant, setup.motion.get(), controller, nullptr, StateVec()};
  const Chart chart(nw, quaternions);
  lin.dimension = chart.dim();
  lin.period = setup.options.T;
  lin.sampled = lin.period > 0.0;
  simulation::IntegratorOptions integ = setup.options.integrator;
  integ.rtol = std::min(integ.rtol, opt.sampled_rtol);
  integ.atol = std::min(integ.atol, opt.sampled_atol);

  lin.continuous_form = controller->has_continuous_form();
  if (lin.continuous_form) {
    std::vector<double> w_dot(nw);
    const auto* base = &w_eq;  // the chart's base point: the equilibrium being linearised about
    auto f = [&](const std::vector<double>& w) {
      simulation::continuous_closed_loop_rhs(loop, lin.t_eq, w.data(), w_dot.data());
      return chart.rate(base->data(), w_dot.data());
    };

    // Newton on f = 0 in the chart, when the nominal point is not an equilibrium (model error).
    Eigen::MatrixXd A = jacobian(chart, w_eq, opt.h, f);
    lin.residual = f(w_eq).norm();
    for (int iter = 0; iter < opt.newton_iterations && lin.residual > 1e-9; ++iter) {
      std::vector<double> w_new(nw);
      chart.retract(w_eq.data(), -A.partialPivLu().solve(f(w_eq)), w_new.data());
      base = &w_new;
      const double r_new = f(w_new).norm();
      base = &w_eq;
      if (!(r_new < lin.residual)) break;
      w_eq = w_new;
      lin.residual = r_new;
      A = jacobian(chart, w_eq, opt.h, f);
    }
    if (!(lin.residual < 1e-6)) {
      std::ostringstream os;
      os << "linearisation: no equilibrium found at the end of the motion (residual " << lin.residual << ")";
      throw std::runtime_error(os.str());
    }
    lin.eigenvalues = sorted_eigenvalues(A, false);
    lin.max_real_part = lin.eigenvalues.front().real();
  } else {
    // A law that exists on samples only (a difference quotient over T): the equilibrium is the
    // fixed point of the one-sample map (fixed_point.hpp, as `certify` finds it), and there is
    // no continuous-time A. With an actuator delay the same point is the delayed map's fixed
    // point with every command in flight equal to its command (the input is then constant).
    if (!lin.sampled)
      throw std::logic_error("linearisation: a controller without a continuous-time form needs a sampling period");
    const FixedPointSearch fp = find_fixed_point(
        chart, w_eq,
        [&](const std::vector<double>& w, std::vector<double>& next) {
          next = w;
          simulation::sample_step(loop, lin.t_eq, lin.period, integ, next.data(), next.data() + ns);
        },
        FixedPointOptions{opt.h, 12, 1e-11});
    // Accepted as `certify` accepts its fixed point (1e3 x the tolerance, in chart units); the
    // residual is reported per second, comparable with the continuous one.
    lin.residual = fp.residual / lin.period;
    if (!(fp.residual <= 1e-8)) {
      std::ostringstream os;
      os << "linearisation: no fixed point of the one-sample map found at the end of the motion (residual " << fp.residual
         << " after " << fp.iterations << " Newton steps)";
      throw std::runtime_error(os.str());
    }
    w_eq = fp.w;
    lin.max_real_part = std::nan("");
  }

  lin.equilibrium = w_eq;
  if (lin.sampled) {
    // The actuator's gain (linear) is part of the linearised loop; its limit and rate limit are not.
    const double* gain =
        setup.options.actuator && !setup.options.actuator->gain.empty() ? setup.options.actuator->gain.data() : nullptr;
    if (input)
      fill_input_sensitivity(loop, lin.t_eq, lin.period, setup.options.actuator ? setup.options.actuator->delay : 0.0, gain,
                             integ, w_eq, ns, quaternions, opt.h, *input);
    if (setup.options.actuator) {
      // The state augmented with the commands in flight, each at the equilibrium command c*
      // (the held command in the steady state), Euclidean coordinates in the chart.
      const int na = plant.actuator_count();
      double c_eq[kMaxP];
      simulation::sample_command(loop, lin.t_eq, lin.period, w_eq.data(), w_eq.data() + ns, c_eq);
      for (int j = 0; j < na; ++j) c_eq[j] *= gain ? gain[j] : 1.0;  // in flight: the commands as applied
      auto multipliers = [&](double d) {
        const long nb = simulation::commands_in_flight(lin.period, d);
        std::vector<double> wa(w_eq);
        for (long b = 0; b < nb; ++b) wa.insert(wa.end(), c_eq, c_eq + na);
        const Chart augmented(static_cast<int>(wa.size()), quaternions);
        auto F = [&](const std::vector<double>& w) {
          std::vector<double> next = w;
          simulation::delayed_sample_step(loop, lin.t_eq, lin.period, d, integ, next.data(), next.data() + ns, next.data() + nw,
                                          nullptr, nullptr, gain);
          return augmented.local(wa.data(), next.data());
        };
        return sorted_eigenvalues(jacobian(augmented, wa, opt.h, F), true);
      };
      lin.has_actuator = true;
      lin.delay = setup.options.actuator->delay;
      lin.delayed_commands = static_cast<int>(simulation::commands_in_flight(lin.period, lin.delay));
      lin.multipliers = multipliers(lin.delay);
      lin.spectral_radius = std::abs(lin.multipliers.front());
      // The delay limit: the first grid point (T/4 apart) where the radius reaches 1, then
      // bisection between it and the point before.
      auto radius = [&](double d) { return std::abs(multipliers(d).front()); };
      const double T = lin.period, step = T / 4;
      lin.delay_limit_bound = opt.max_delay_periods * T;
      lin.stable_without_delay = radius(0.0) < 1.0;
      if (lin.stable_without_delay) {
        double lo = 0.0, hi = -1.0;
        for (int i = 1; i * step <= lin.delay_limit_bound * (1 + 1e-12); ++i) {
          if (radius(i * step) >= 1.0) {
            hi = i * step;
            break;
          }
          lo = i * step;
        }
        if (hi > 0.0) {
          while (hi - lo > 1e-4 * T) {
            const double mid = 0.5 * (lo + hi);
            (radius(mid) < 1.0 ? lo : hi) = mid;
          }
          lin.delay_limit = lo;
        }
      }
    } else {
      auto F = [&](const std::vector<double>& w) {
        std::vector<double> next = w;
        simulation::sample_step(loop, lin.t_eq, lin.period, integ, next.data(), next.data() + ns);
        return chart.local(w_eq.data(), next.data());
      };
      if (!sens) {
        lin.multipliers = sorted_eigenvalues(jacobian(chart, w_eq, opt.h, F), true);
        lin.spectral_radius = std::abs(lin.multipliers.front());
        return lin;
      }
      // The same sample from a measurement y (exact: the state's coordinates), returning the next
      // state in the chart and the actuator command: [x_k+1; c_k].
      const int nd = chart.dim(), na = plant.actuator_count();
      auto step = [&](const std::vector<double>& w, const double* y) {
        std::vector<double> next = w;
        double c[kMaxP];
        simulation::sample_step_measured(loop, lin.t_eq, lin.period, integ, y, next.data(), next.data() + ns, c);
        Eigen::VectorXd out(nd + na);
        out << chart.local(w_eq.data(), next.data()), Eigen::Map<const Eigen::VectorXd>(c, na);
        return out;
      };
      const Eigen::MatrixXd J_state =
          jacobian(chart, w_eq, opt.h, [&](const std::vector<double>& w) { return step(w, w.data()); });
      const std::vector<double> y_eq(w_eq.begin(), w_eq.begin() + nc);
      const Chart flat(nc, {});  // the measurement error, channel by channel
      const Eigen::MatrixXd J_meas =
          jacobian(flat, y_eq, opt.h, [&](const std::vector<double>& y) { return step(w_eq, y.data()); });
      sens->A = J_state.topRows(nd);
      sens->C = J_state.bottomRows(na);
      sens->B = J_meas.topRows(nd);
      sens->D = J_meas.bottomRows(na);
      lin.multipliers = sorted_eigenvalues(sens->A, true);
      lin.spectral_radius = std::abs(lin.multipliers.front());

      // The logged errors (simulation's log_row): x~_d and eps~_d against X_d(end), e_e against the estimate.
      const systems::Layout L = plant.layout();
      const controllers::Observer* of = controller->observer();
      trajectory::DesiredState d;
      setup.motion->evaluate(lin.t_eq, d);
      auto errors = [&](const std::vector<double>& w) { return logged_errors(plant, of, ns, d.X_d, w.data()); };
      const Eigen::MatrixXd E = jacobian(chart, w_eq, opt.h, errors);
      const Eigen::VectorXd e0 = errors(w_eq);
      const int ne = of ? L.p() : 0;
      sens->E_pos = E.topRows(L.n);
      sens->E_att = E.middleRows(L.n, 3 * L.l);
      sens->E_est = E.bottomRows(ne);
      sens->e_pos0 = e0.head(L.n);
      sens->e_att0 = e0.segment(L.n, 3 * L.l);
      sens->e_est0 = e0.tail(ne);
    }
  }
  return lin;
}

}  // namespace ofc::stability

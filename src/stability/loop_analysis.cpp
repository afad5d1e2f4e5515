#include "stability/loop_analysis.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <cmath>

#include "scenario/assembly.hpp"
#include "scenario/input_error.hpp"

namespace ofc::stability {

namespace {

constexpr double kPi = 3.14159265358979323846;

/// The lowest frequency of the grid: 1e-4 pi / T, or a decade below the slowest open-loop pole
/// frequency |ln z| / T above 1e-6 pi / T (slower ones are the integrators at z = 1, to the
/// linearisation's precision).
double lowest_frequency(const DiscreteLoop& loop) {
  double w = 1e-4 * kPi / loop.T;
  const Eigen::VectorXcd ev = Eigen::EigenSolver<Eigen::MatrixXd>(loop.A, false).eigenvalues();
  for (Eigen::Index i = 0; i < ev.size(); ++i) {
    if (std::abs(ev(i)) < 1e-12) continue;
    const double wn = std::abs(std::log(ev(i))) / loop.T;
    if (wn > 1e-6 * kPi / loop.T) w = std::min(w, 0.1 * wn);
  }
  return w;
}

/// L at z = 1 when finite (no open-loop pole there).
std::optional<Eigen::MatrixXcd> response_at_dc(const DiscreteLoop& loop) {
  const Eigen::VectorXcd ev = Eigen::EigenSolver<Eigen::MatrixXd>(loop.A, false).eigenvalues();
  if ((ev.array() - std::complex<double>(1.0, 0.0)).abs().minCoeff() < 1e-9) return std::nullopt;
  const Eigen::MatrixXcd L = response(loop, std::complex<double>(1.0, 0.0));
  if (!L.allFinite()) return std::nullopt;
  return L;
}

}  // namespace

LoopAnalysis analyse_loop(const scenario::Scenario& sc, const LoopAnalysisOptions& opt) {
  if (!(sc.period > 0))
    throw InputError(sc.file, "sampling.period",
                     "expected a sampled-data scenario (a period > 0): `loop` breaks the sampled loop at the plant input");
  scenario::Setup setup = scenario::build_setup(sc);
  LoopAnalysis a;
  LinearisationOptions lopt;
  lopt.max_delay_periods = 0;  // the delay limit is delay_margin_exact.hpp's here, not re-linearised
  linearise(setup, lopt, nullptr, &a.input);
  a.period = sc.period;
  a.delay = a.input.delay;
  a.skew = opt.skew;
  a.loop = from_plant_input(a.input);
  a.channels = a.loop.channels();
  a.states = a.loop.states();
  a.spectral_radius = closed_loop_radius(a.loop, Eigen::MatrixXcd::Identity(a.channels, a.channels));
  a.stable = a.spectral_radius < 1.0;
  a.delay_exact = exact_delay_margin(a.input, opt.delay_periods);
  a.grid = frequency_grid(a.period, lowest_frequency(a.loop), opt.points);
  if (!a.stable) {
    a.unstable_reason = "the closed loop is not stable (spectral radius " + std::to_string(a.spectral_radius) +
                        " >= 1): a margin measures how far a stable loop is from instability";
    return a;
  }
  const auto dc = response_at_dc(a.loop);
  for (int i = 0; i < a.channels; ++i) {
    auto Li = [&, i](double w) { return loop_at_a_time(response_at(a.loop, w), i); };
    std::optional<std::complex<double>> at_dc;
    if (dc) at_dc = loop_at_a_time(*dc, i);
    a.per_channel.push_back(channel_margins(Li, a.grid, at_dc, opt.skew));
  }
  a.all = all_channels_disk(a.loop, a.grid, opt.skew);
  return a;
}

std::vector<std::string> loop_csv_columns(int p) {
  std::vector<std::string> c{"w"};
  auto each = [&](const char* name) {
    for (int i = 1; i <= p; ++i) c.push_back(std::string(name) + "_" + std::to_string(i));
  };
  each("Lii_db");
  each("Lii_deg");
  each("Li_db");
  each("Li_deg");
  each("Li_re");
  each("Li_im");
  each("sigma_L");
  each("sigma_S");
  c.push_back("mu_upper");
  return c;
}

std::vector<std::vector<double>> loop_csv_rows(const LoopAnalysis& a) {
  const int p = a.channels;
  std::vector<std::vector<double>> rows;
  std::vector<double> prev_ii(p, 0.0), prev_i(p, 0.0);
  auto unwrap = [](double deg, double prev) {
    while (deg - prev > 180.0) deg -= 360.0;
    while (deg - prev < -180.0) deg += 360.0;
    return deg;
  };
  for (std::size_t k = 0; k < a.grid.size(); ++k) {
    const Eigen::MatrixXcd L = response_at(a.loop, a.grid[k]);
    std::vector<double> r{a.grid[k]};
    std::vector<double> mag_ii, deg_ii, mag_i, deg_i, re_i, im_i;
    for (int i = 0; i < p; ++i) {
      const std::complex<double> lii = L(i, i), li = loop_at_a_time(L, i);
      double dii = std::arg(lii) * 180.0 / kPi, di = std::arg(li) * 180.0 / kPi;
      if (k > 0) dii = unwrap(dii, prev_ii[i]), di = unwrap(di, prev_i[i]);
      prev_ii[i] = dii, prev_i[i] = di;
      mag_ii.push_back(20.0 * std::log10(std::abs(lii)));
      deg_ii.push_back(dii);
      mag_i.push_back(20.0 * std::log10(std::abs(li)));
      deg_i.push_back(di);
      re_i.push_back(li.real());
      im_i.push_back(li.imag());
    }
    for (const auto* v : {&mag_ii, &deg_ii, &mag_i, &deg_i, &re_i, &im_i}) r.insert(r.end(), v->begin(), v->end());
    const Eigen::VectorXd sL = Eigen::JacobiSVD<Eigen::MatrixXcd>(L).singularValues();
    Eigen::MatrixXcd IL = L;
    IL.diagonal().array() += std::complex<double>(1.0, 0.0);
    const Eigen::VectorXd sS = Eigen::JacobiSVD<Eigen::MatrixXcd>(IL).singularValues().reverse().cwiseInverse();
    for (int i = 0; i < p; ++i) r.push_back(sL(i));
    for (int i = 0; i < p; ++i) r.push_back(sS(i));
    r.push_back(a.all ? a.all->mu_upper_on_grid[k] : NAN);
    rows.push_back(std::move(r));
  }
  return rows;
}

}  // namespace ofc::stability

// `ofc loop`: gain, phase, delay and disk margins of the sampled loop at the plant input
// (docs/reference/loop.md, docs/cli.md): a thin layer over stability::analyse_loop.
#include <cmath>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "cli/commands.hpp"
#include "cli/version.hpp"
#include "io/loop_json.hpp"
#include "io/number_text.hpp"
#include "io/scenario.hpp"
#include "stability/loop_analysis.hpp"

namespace ofc::cli {

void add_loop(CLI::App& app, LoopOptions& opt) {
  auto* sub = app.add_subcommand(
      "loop", "Gain, phase, delay and disk margins of the sampled loop broken at the plant input (docs/reference/loop.md)");
  sub->add_option("scenario", opt.scenario, "Scenario JSON file (sampled data)")->required();
  sub->add_option("--json", opt.json, "Write the margins as JSON to this file");
  sub->add_option("--csv", opt.csv, "Write the frequency responses (Bode, Nyquist, singular values) as CSV to this file");
  sub->add_option("--skew", opt.skew, "Skew sigma in [-1, 1] of the disk margins (0: balanced; default 0)");
  sub->add_option("--points", opt.points, "Frequencies on the grid up to pi/T (default 2000; crossings and peaks are refined)");
}

namespace {

std::string num(double v) { return io::significant(v, 6); }

std::string db(double k) { return num(20.0 * std::log10(k)) + " dB"; }

void print_gain(const char* side, const stability::MarginValue& m, std::ostream& o) {
  o << "    gain margin " << side << ": ";
  if (m.value) o << num(*m.value) << " (" << db(*m.value) << ") at " << num(m.frequency) << " rad/s\n";
  else
    o << "none: " << m.reason << "\n";
}

void print_report(const scenario::Scenario& sc, const stability::LoopAnalysis& a, std::ostream& o) {
  o << "ofc loop: " << sc.name << " (" << sc.file << ")\n"
    << "Loop broken at the plant input (the held command, after the actuator), linearised about the end of the motion\n"
    << "  T = " << num(a.period) << " s, actuator delay " << num(a.delay) << " s, " << a.channels << " channels, " << a.states
    << " states; closed loop spectral radius " << std::setprecision(10) << a.spectral_radius << " ("
    << (a.stable ? "stable" : "NOT stable") << ")\n"
    << "  frequencies: " << a.grid.size() << " from " << num(a.grid.front()) << " to pi/T = " << num(a.grid.back())
    << " rad/s, crossings and peaks refined; disk skew sigma = " << num(a.skew) << "\n";
  if (!a.stable) o << "  margins: none: " << a.unstable_reason << "\n";
  for (std::size_t i = 0; i < a.per_channel.size(); ++i) {
    const auto& c = a.per_channel[i];
    o << "  channel " << i + 1 << " (broken alone, the others closed):\n";
    print_gain("low ", c.gain_low, o);
    print_gain("high", c.gain_high, o);
    o << "    phase margin: ";
    if (c.phase.value) o << num(*c.phase.value) << " deg at " << num(c.phase.frequency) << " rad/s\n";
    else
      o << "none: " << c.phase.reason << "\n";
    o << "    delay margin (classical, min over crossings of PM/w): ";
    if (c.delay.value) o << num(*c.delay.value) << " s (at " << num(c.delay.frequency) << " rad/s)\n";
    else
      o << "none: " << c.delay.reason << "\n";
    o << "    disk margin alpha = " << num(c.disk_alpha) << " at " << num(c.disk_frequency) << " rad/s: gains ["
      << num(c.disk.gain_min) << ", " << (c.disk.gain_max ? num(*c.disk.gain_max) : std::string("inf")) << "] ("
      << db(c.disk.gain_min) << ", " << (c.disk.gain_max ? db(*c.disk.gain_max) : std::string("+inf dB")) << "), phase +/- "
      << num(c.disk.phase) << " deg\n";
  }
  if (a.all) {
    const auto& d = *a.all;
    o << "  all channels at once (mu of S + (sigma - 1)/2 I, diagonal complex perturbations):\n"
      << "    disk margin alpha in [" << num(d.alpha_lower) << ", " << num(d.alpha_upper)
      << "] (lower: D-scaling upper bound of mu; "
      << "upper: a destabilising perturbation found) at " << num(d.frequency) << " rad/s\n"
      << "    guaranteed: gains [" << num(d.disk.gain_min) << ", "
      << (d.disk.gain_max ? num(*d.disk.gain_max) : std::string("inf")) << "] on every channel at once, phase +/- "
      << num(d.disk.phase) << " deg\n"
      << "    the perturbation inserted into the linear loop: an eigenvalue at distance " << num(d.check_distance)
      << " from e^{j w T}\n";
  }
  o << "  delay margin (exact: extra input delay at which the spectral radius reaches 1): ";
  if (a.delay_exact.extra) o << num(*a.delay_exact.extra) << " s (" << num(*a.delay_exact.extra / a.period) << " T)\n";
  else
    o << "none: " << a.delay_exact.reason << "\n";
}

}  // namespace

int run_loop(const LoopOptions& opt) {
  const scenario::Scenario sc = io::load_scenario(opt.scenario);
  for (const auto& w : sc.warnings) std::cerr << "warning: " << w << "\n";
  if (!(opt.skew >= -1.0 && opt.skew <= 1.0))
    throw InputError("command line", "--skew", "expected a number in [-1, 1], got " + num(opt.skew));
  if (opt.points < 16 || opt.points > 1000000)
    throw InputError("command line", "--points", "expected an integer in [16, 1000000], got " + std::to_string(opt.points));
  stability::LoopAnalysisOptions lo;
  lo.skew = opt.skew;
  lo.points = opt.points;
  const stability::LoopAnalysis a = stability::analyse_loop(sc, lo);
  print_report(sc, a, std::cout);
  if (!opt.json.empty()) io::write_loop_json(opt.json, sc.name, a, version_string());
  if (!opt.csv.empty()) io::write_loop_csv(opt.csv, a);
  return a.stable ? 0 : 1;
}

}  // namespace ofc::cli

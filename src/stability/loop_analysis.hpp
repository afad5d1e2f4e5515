#pragma once
/// The whole of `ofc loop` as one function (docs/reference/loop.md): the sampled loop linearised
/// about the end of the motion as `check` linearises it (actuator delay included), broken at the
/// plant input; per channel the classical and disk margins with the others closed; the disk margin
/// of all channels at once; the exact delay margin beside the classical estimate; and the
/// frequency responses the csv gives.
#include <optional>
#include <string>
#include <vector>

#include "scenario/spec.hpp"
#include "stability/delay_margin_exact.hpp"
#include "stability/disk_margin_mimo.hpp"
#include "stability/input_loop.hpp"
#include "stability/linearisation.hpp"
#include "stability/loop_margins.hpp"

namespace ofc::stability {

struct LoopAnalysisOptions {
  double skew = 0.0;            ///< sigma in [-1, 1]
  int points = 2000;            ///< frequency grid, log-spaced up to pi/T
  double delay_periods = 40.0;  ///< the exact delay margin is searched up to this many T
};

struct LoopAnalysis {
  double period = 0;           ///< [s] T
  double delay = 0;            ///< [s] the scenario's actuator delay
  int channels = 0;            ///< p
  int states = 0;              ///< of the loop broken at the plant input
  double spectral_radius = 0;  ///< of the closed loop (as `check`)
  bool stable = false;
  double skew = 0;
  std::vector<double> grid;  ///< [rad/s]
  std::vector<ChannelMargins> per_channel;
  std::optional<AllChannelsDisk> all;  ///< none when the loop is not stable
  ExactDelayMargin delay_exact;
  std::string unstable_reason;  ///< when not stable: why the margins are null
  DiscreteLoop loop;            ///< L(z) at the plant input
  InputSensitivity input;
};

/// Throws InputError naming `sampling.period` for a continuous-time scenario.
LoopAnalysis analyse_loop(const scenario::Scenario& scenario, const LoopAnalysisOptions& options = {});

/// One row of the csv per grid frequency: per channel |L_ii| [dB], arg L_ii [deg, unwrapped along
/// the grid], then per channel the loop-at-a-time L_i's |.| [dB], arg [deg, unwrapped], Re, Im;
/// the singular values of L and of S = (I + L)^-1 (descending); the all-channel mu upper bound.
std::vector<std::string> loop_csv_columns(int channels);
std::vector<std::vector<double>> loop_csv_rows(const LoopAnalysis& analysis);

}  // namespace ofc::stability

#pragma once
/// One function per subcommand; `main` wires them to CLI11 and is the one place that prints an
/// error and chooses the exit status (0 success, 1 negative answer or failed run, 2 bad input).
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace ofc::cli {

struct SimulateOptions {
  std::string scenario;
  std::string csv;                         ///< default results/<name>.csv
  std::string metrics;                     ///< optional JSON file
  std::string trace;                       ///< optional per-sample t, y, u CSV (sampled data)
  std::string measurement_error;           ///< optional trace t,w_1..w_m added to the measurement (sampled data)
  std::string controller_lib;              ///< optional shared object of an exported controller
  std::string controller_prefix = "ofc_";  ///< its --prefix
  bool stats = false;                      ///< print integrator counters and in-process time
  bool quiet = false;
};

void add_simulate(CLI::App& app, SimulateOptions& opt);
int run_simulate(const SimulateOptions& opt);

struct CheckOptions {
  std::string scenario;
  double rho = 0.0;  ///< the radius to check; not given: the largest admissible one
  bool rho_given = false;
  std::string json;         ///< optional JSON report (docs/cli.md)
  bool synthesize = false;  ///< propose the smallest scaled gains satisfying (B11)-(B14) at rho
  std::string out;          ///< synthesised scenario (default results/<name>_synthesized.json)
};

void add_check(CLI::App& app, CheckOptions& opt);
int run_check(const CheckOptions& opt);

struct SweepOptions {
  std::string sweep;
  std::string csv;      ///< default results/<name>.csv
  std::string summary;  ///< default <csv stem>.summary.csv
  int jobs = 0;         ///< 0: all cores
  std::string shard;    ///< "K/N"
  bool resume = false;
  bool check = false;
  bool predict = false;
  bool quiet = false;
};

void add_sweep(CLI::App& app, SweepOptions& opt);
int run_sweep(const SweepOptions& opt);

struct MergeOptions {
  std::vector<std::string> shards;
  std::string csv;
  std::string summary;
};

void add_merge(CLI::App& app, MergeOptions& opt);
int run_merge(const MergeOptions& opt);

struct TuneOptions {
  std::string tune;
  std::string out;                     ///< default results/<name>_tuned.json
  std::string evaluations;             ///< default results/<name>.evaluations.csv
  int jobs = 0;                        ///< threads per evaluation; 0: all cores
  int pareto = 0;                      ///< K > 0: the front of K tunings over chatter weights
  std::vector<double> pareto_weights;  ///< {lo, hi}; empty: the file's chatter weight /8 .. x8
  std::string front;                   ///< default results/<name>.front.csv
  bool quiet = false;
  bool progress = false;  ///< progress lines even when stderr is not a terminal
};

void add_tune(CLI::App& app, TuneOptions& opt);
int run_tune(const TuneOptions& opt);

struct RegionOptions {
  std::string scenario;
  int directions = 16;
  std::optional<std::uint64_t> seed;  ///< default: the scenario's sensor.seed
  double tolerance = 1e-2;
  double resolution = 0.05;
  double min_scale = 1e-3;
  double max_scale = 10.0;
  std::optional<double> t_final;
  std::string csv, json, slice, slice_csv;  ///< defaults results/<name>_region{.csv,.json,_slice.csv}
  int slice_directions = 16;
  int jobs = 0;  ///< 0: all cores
  bool quiet = false;
  bool progress = false;  ///< progress lines even when stderr is not a terminal
};

void add_region(CLI::App& app, RegionOptions& opt);
int run_region(const RegionOptions& opt);

struct MarginsOptions {
  std::string scenario;
  std::string csv, json;     ///< defaults results/<name>_margins.csv / .json (curves: <csv stem>_curves.csv)
  double rms_factor = 2.0;   ///< bound: status ok and rms within this factor of the nominal run's
  int seeds = 3;             ///< seeds for noise-dependent stresses
  double resolution = 0.05;  ///< relative
  double max_factor = 64.0;  ///< far end of the scale stresses and of T
  std::optional<double> t_final;
  int jobs = 0;
  std::vector<std::string> stresses;  ///< --stress: only these (campaign::parse_stress_choice); empty: all
  bool progress = false;              ///< progress lines even when stderr is not a terminal
};

void add_margins(CLI::App& app, MarginsOptions& opt);
int run_margins(const MarginsOptions& opt);

struct LoopOptions {
  std::string scenario;
  std::string json;   ///< optional margins JSON (docs/reference/loop.md)
  std::string csv;    ///< optional frequency responses CSV
  double skew = 0.0;  ///< sigma of the disk margins, in [-1, 1]
  int points = 2000;  ///< frequency grid
};

void add_loop(CLI::App& app, LoopOptions& opt);
int run_loop(const LoopOptions& opt);

struct ExportOptions {
  std::string scenario;
  std::string out;                   ///< folder of the generated files
  std::string precision = "double";  ///< double or float
  std::string prefix = "ofc_";
  bool quiet = false;
};

void add_export(CLI::App& app, ExportOptions& opt);
int run_export(const ExportOptions& opt);

struct CertifyOptions {
  std::string scenario;
  std::string json;           ///< optional JSON certificate (docs/reference/certify.md)
  double noise_sigmas = 4.0;  ///< K: the noise part of the error box, K sigma
  std::string adversarial;    ///< optional measurement error trace attaining the largest l1 bound
  bool linear_only = false;   ///< skip the nonlinear certificate (the level set)
};

void add_certify(CLI::App& app, CertifyOptions& opt);
int run_certify(const CertifyOptions& opt);

struct DesignOptions {
  std::string design;
  std::string out;  ///< folder of the design's files (default results/<name>/)
  int jobs = 0;     ///< threads per candidate; 0: all cores
  bool quiet = false;
  bool progress = false;  ///< progress lines even when stderr is not a terminal
};

void add_design(CLI::App& app, DesignOptions& opt);
int run_design(const DesignOptions& opt);

}  // namespace ofc::cli

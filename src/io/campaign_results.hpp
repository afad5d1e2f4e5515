#pragma once
/// The result files of `ofc region` and `ofc margins` (docs/reference/outputs.md): CSV tables and a
/// JSON summary each, written atomically.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "campaign/margins.hpp"
#include "campaign/region.hpp"

namespace ofc::io {

/// What `region` found, and what it was asked.
struct RegionReport {
  std::string scenario_file, name, version;
  int directions = 0;
  std::uint64_t seed = 0;
  campaign::RegionOptions options;
  double t_final = 0, theorem_radius = 0, initial_norm = 0;
  std::optional<double> rho;
  std::vector<std::vector<double>> direction_vectors;
  std::vector<campaign::RegionRadius> radii;
  std::vector<std::string> labels;            ///< of the components of zeta
  int slice_i = 0, slice_j = 0;               ///< 0-based components of the slice
  std::vector<campaign::RegionRadius> slice;  ///< empty: no slice
};

struct RegionFiles {
  std::string csv, json, slice_csv;
};

/// The contents of region's three files. csv: direction, radius, capped, reason, d_1..d_K;
/// slice_csv: angle, radius, x, y (empty without a slice); json: the summary (min / median /
/// max, Theorem 1's radius, the options), naming the CSV files of `files` (no name when empty:
/// the Python module's ofc.region writes no file).
struct RegionTexts {
  std::string csv, slice_csv, json;
};
RegionTexts region_texts(const RegionFiles& files, const RegionReport& r);
void write_region_files(const RegionFiles& files, const RegionReport& r);

struct MarginsReport {
  std::string scenario_file, name, version;
  campaign::MarginsOptions options;
  double t_final = 0;
  campaign::NominalRun nominal;
  std::vector<campaign::MarginRow> rows;
  std::optional<campaign::PeriodLimit> lin;
  std::string lin_error;
  std::optional<campaign::DelayLimit> lin_delay;  ///< sampled output feedback only
  std::string lin_delay_error;
};

struct MarginsFiles {
  std::string csv, curves, json;
};

/// The contents of margins' three files. csv: one row per stress; curves: every evaluated run;
/// json: the summary with the linearised period limit, naming the CSV files of `files` (no name
/// when empty).
struct MarginsTexts {
  std::string csv, curves, json;
};
MarginsTexts margins_texts(const MarginsFiles& files, const MarginsReport& r);
void write_margins_files(const MarginsFiles& files, const MarginsReport& r);

}  // namespace ofc::io

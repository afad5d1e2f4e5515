#pragma once
/// The measurement error trace file (docs/reference/certify.md): CSV with the header
/// `t,w_1,..,w_m`, one row per control sample in time order, w in the measurement's channel order
/// (`ofc certify --adversarial` writes it, `ofc simulate --measurement-error` reads it).
#include <string>

#include <Eigen/Core>

#include "simulation/measurement_error.hpp"

namespace ofc::io {

/// Read `path` for a loop with `channels` measured channels sampled at `period`. Throws
/// InputError naming the file, the row (1 = the header) and the column: a header other than
/// t,w_1..w_m (a column count that does not match the measurement), a field that is not a finite
/// number, a time that is not a sampling instant k T (to 1e-6 T) or not after the previous row's.
simulation::MeasurementErrorTrace read_measurement_error(const std::string& path, int channels, double period);

/// Write rows k = first .. first + W.rows() - 1 (times k T, row k - first of W) atomically.
/// Throws OutputError.
void write_measurement_error(const std::string& path, const Eigen::MatrixXd& W, long first_sample, double period,
                             const std::string& comment);

}  // namespace ofc::io

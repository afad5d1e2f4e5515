#pragma once
/// A small emitter of C99 text: numbers printed so that the C compiler reads back exactly the
/// value ofc holds, and constant tables.
///
/// Double: `%.17g` (17 significant digits round-trip every IEEE double), with ".0" added to an
/// integral value so that the literal is a floating constant. Float: the value rounded to float
/// first, then `%.9g` (9 digits round-trip every float) with an `f` suffix.
#include <string>
#include <vector>

namespace ofc::exporter {

enum class Precision { double_precision, float_precision };

/// The C literal for `v` in the given precision. Non-finite values have no C99 literal: throws
/// std::invalid_argument (a scenario's numbers are finite by the time they reach here).
std::string c_number(double v, Precision precision);

/// `{a, b, c}` (a single `0` for an empty list: C99 has no empty initialiser or zero-length array).
std::string c_array(const std::vector<double>& values, Precision precision);

/// `{{a, b}, {c, d}}` for rows of equal length (one zero row of `width` when there are none).
std::string c_rows(const std::vector<std::vector<double>>& rows, std::size_t width, Precision precision);

}  // namespace ofc::exporter

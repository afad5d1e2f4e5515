#pragma once
/// The rows of a CSV file ofc wrote, as column name -> text, split as the writers quote
/// (io::split_csv_line). For the CLI tests that read sweep, margins and tune results.
#include <cstddef>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "io/sweep_csv.hpp"

namespace ofc::test {

using CsvRow = std::map<std::string, std::string>;

/// The rows after `skip` leading lines (comment lines a file starts with) and the header.
inline std::vector<CsvRow> read_csv_rows(const std::string& text, int skip = 0) {
  std::istringstream in(text);
  std::string line;
  for (int k = 0; k < skip; ++k) std::getline(in, line);
  std::getline(in, line);
  const auto cols = io::split_csv_line(line);
  std::vector<CsvRow> rows;
  while (std::getline(in, line)) {
    const auto f = io::split_csv_line(line);
    CsvRow r;
    for (std::size_t k = 0; k < cols.size() && k < f.size(); ++k) r[cols[k]] = f[k];
    rows.push_back(r);
  }
  return rows;
}

}  // namespace ofc::test

#pragma once
/// Result files written so that an interrupted run leaves either the previous file or the
/// complete new one: the content goes to a temporary file in the same folder, is flushed, and is
/// renamed into place (rename is atomic within a file system).
#include <functional>
#include <ostream>
#include <string>
#include <vector>

namespace ofc::io {

/// Write `path` atomically with the content produced by `write`. Creates missing parent folders.
/// Throws std::runtime_error naming the path on failure (the target is then untouched).
void write_atomically(const std::string& path, const std::function<void(std::ostream&)>& write);

/// Shortest text that reads back as the same double (std::to_chars), "nan"/"inf" spelled out.
std::string format_double(double v);

/// A CSV with a header row; `data` is row-major with columns.size() values per row.
void write_csv(const std::string& path, const std::vector<std::string>& columns, const std::vector<double>& data);

}  // namespace ofc::io

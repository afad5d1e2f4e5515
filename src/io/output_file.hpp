#pragma once
/// Result files written so that an interrupted run leaves either the previous file or the
/// complete new one: the content goes to a temporary file in the same folder, is flushed, and is
/// renamed into place (rename is atomic within a file system).
#include <functional>
#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

namespace ofc::io {

/// A result file that cannot be written (a folder in its place, a parent that is a file, a full
/// disk). The command line named the file, so the CLI treats it as invalid input (exit 2).
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Write `path` atomically with the content produced by `write`. Creates missing parent folders.
/// Throws OutputError naming the path on failure, and rethrows what `write` throws; either way
/// the target is untouched and the temporary file removed.
void write_atomically(const std::string& path, const std::function<void(std::ostream&)>& write);

/// Before writing `path` through a temporary file: check_writable, create missing parent folders,
/// remove the `path`.tmp.PID files of processes that no longer exist (killed while writing it),
/// and return the temporary's name (beside `path`, so that the rename is atomic). Throws OutputError.
std::string prepare_output(const std::string& path);

/// Renames the finished temporary `tmp` to `path` (atomic within a file system); on failure
/// removes `tmp` and throws OutputError naming `path`.
void rename_into_place(const std::string& tmp, const std::string& path);

/// Throws OutputError when `path` can certainly not be written as a file: it is a folder, or an
/// existing ancestor of it is not a folder. No side effects (checked before a long run).
void check_writable(const std::string& path);

/// Shortest text that reads back as the same double (std::to_chars), "nan"/"inf" spelled out.
std::string format_double(double v);

/// A CSV with a header row; `data` is row-major with columns.size() values per row.
void write_csv(const std::string& path, const std::vector<std::string>& columns, const std::vector<double>& data);

}  // namespace ofc::io

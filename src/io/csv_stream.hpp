#pragma once
/// A CSV written row by row as a run produces it (a run need not hold its history), with the
/// guarantee of write_atomically: the rows go to a temporary file in the target's folder, and
/// only commit() renames it into place, so an interrupted run leaves the previous file or the
/// complete new one. A writer destroyed without commit() removes its temporary file.
#include <cstdio>
#include <string>
#include <vector>

namespace ofc::io {

class CsvStreamWriter {
 public:
  /// Creates missing parent folders and the temporary file, and writes the header row (and a
  /// first `# ...` comment line when `comment` is not empty). Throws OutputError.
  CsvStreamWriter(const std::string& path, const std::vector<std::string>& columns, const std::string& comment = "");
  ~CsvStreamWriter();
  CsvStreamWriter(const CsvStreamWriter&) = delete;
  CsvStreamWriter& operator=(const CsvStreamWriter&) = delete;

  /// One row of `count` numbers (shortest round-trip text). Throws OutputError on a write error.
  void row(const double* values, std::size_t count);
  /// One whole line as given (e.g. an io::csv_line of text fields), flushed at once, so the
  /// temporary file always holds every complete line so far. Throws OutputError.
  void line(const std::string& text);
  /// Flushes and renames into place. Throws OutputError.
  void commit();

 private:
  std::string path_, tmp_;
  std::FILE* f_ = nullptr;
  std::string line_;
};

}  // namespace ofc::io

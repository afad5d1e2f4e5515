#include "io/csv_stream.hpp"

#include <filesystem>

#include "io/output_file.hpp"

namespace ofc::io {

namespace fs = std::filesystem;

CsvStreamWriter::CsvStreamWriter(const std::string& path, const std::vector<std::string>& columns, const std::string& comment)
    : path_(path), tmp_(prepare_output(path)) {
  f_ = std::fopen(tmp_.c_str(), "wb");
  if (!f_) throw OutputError(path + ": cannot write (" + tmp_ + ")");
  if (!comment.empty()) std::fprintf(f_, "# %s\n", comment.c_str());
  for (std::size_t j = 0; j < columns.size(); ++j) std::fprintf(f_, "%s%s", j ? "," : "", columns[j].c_str());
  std::fputc('\n', f_);
}

CsvStreamWriter::~CsvStreamWriter() {
  if (!f_) return;
  std::fclose(f_);
  std::error_code ec;
  fs::remove(tmp_, ec);  // not committed: no partial file stays behind
}

void CsvStreamWriter::row(const double* v, std::size_t n) {
  line_.clear();
  for (std::size_t j = 0; j < n; ++j) {
    if (j) line_ += ',';
    line_ += format_double(v[j]);
  }
  line_ += '\n';
  if (std::fwrite(line_.data(), 1, line_.size(), f_) != line_.size()) throw OutputError(path_ + ": write failed");
}

void CsvStreamWriter::line(const std::string& text) {
  if (std::fwrite(text.data(), 1, text.size(), f_) != text.size() || std::fflush(f_) != 0)
    throw OutputError(path_ + ": write failed");
}

void CsvStreamWriter::commit() {
  const bool ok = std::fflush(f_) == 0 && !std::ferror(f_);
  std::fclose(f_);
  f_ = nullptr;
  if (!ok) {
    std::error_code ec;
    fs::remove(tmp_, ec);
    throw OutputError(path_ + ": write failed");
  }
  rename_into_place(tmp_, path_);
}

}  // namespace ofc::io

#include "io/output_file.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <unistd.h>

namespace ofc::io {

std::string prepare_output(const std::string& path) {
  namespace fs = std::filesystem;
  check_writable(path);
  const fs::path target(path);
  if (target.has_parent_path()) {
    std::error_code ec;
    fs::create_directories(target.parent_path(), ec);
    if (ec) throw OutputError(path + ": cannot create its folder (" + ec.message() + ")");
  }
  return path + ".tmp." + std::to_string(::getpid());
}

void rename_into_place(const std::string& tmp, const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw OutputError(path + ": cannot rename into place (" + ec.message() + ")");
  }
}

void write_atomically(const std::string& path, const std::function<void(std::ostream&)>& write) {
  namespace fs = std::filesystem;
  const fs::path tmp = prepare_output(path);
  std::error_code ec;
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw OutputError(path + ": cannot write (" + tmp.string() + ")");
    try {
      write(out);
    } catch (...) {  // the writer failed half way: no partial file may stay behind
      out.close();
      fs::remove(tmp, ec);
      throw;
    }
    out.flush();
    if (!out) {
      out.close();
      fs::remove(tmp, ec);
      throw OutputError(path + ": write failed");
    }
  }
  rename_into_place(tmp.string(), path);
}

void check_writable(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::path p(path);
  if (fs::is_directory(p, ec)) throw OutputError(path + ": is a folder, expected a file name");
  for (p = p.parent_path(); !p.empty(); p = p.parent_path()) {
    if (!fs::exists(p, ec)) continue;
    if (!fs::is_directory(p, ec)) throw OutputError(path + ": cannot write: " + p.string() + " is not a folder");
    return;
  }
}

std::string format_double(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

void write_csv(const std::string& path, const std::vector<std::string>& columns, const std::vector<double>& data) {
  write_atomically(path, [&](std::ostream& out) {
    for (std::size_t j = 0; j < columns.size(); ++j) out << (j ? "," : "") << columns[j];
    out << '\n';
    const std::size_t w = columns.size();
    std::string line;
    for (std::size_t r = 0; w && r < data.size() / w; ++r) {
      line.clear();
      for (std::size_t j = 0; j < w; ++j) {
        if (j) line += ',';
        line += format_double(data[r * w + j]);
      }
      line += '\n';
      out << line;
    }
  });
}

}  // namespace ofc::io

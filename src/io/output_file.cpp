#include "io/output_file.hpp"

#include <signal.h>
#include <unistd.h>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace ofc::io {

namespace {

/// Removes the NAME.tmp.PID files beside `target` whose process no longer exists: a process
/// killed while writing NAME (SIGKILL, a power cut) cannot remove its temporary, and the next
/// writer of NAME is the one that knows the name. A PID that is alive (or that belongs to another
/// user: EPERM) is left alone, as is anything that is not exactly NAME.tmp.DIGITS. Best effort:
/// errors are ignored (the file is only litter).
void remove_stale_temporaries(const std::filesystem::path& target) {
  namespace fs = std::filesystem;
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  const std::string prefix = target.filename().string() + ".tmp.";
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.size() <= prefix.size() || name.size() > prefix.size() + 9 || name.compare(0, prefix.size(), prefix) != 0) continue;
    const std::string digits = name.substr(prefix.size());
    if (digits.find_first_not_of("0123456789") != std::string::npos) continue;
    const long pid = std::stol(digits);
    if (pid <= 0 || pid == ::getpid()) continue;
    if (::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH) continue;
    std::error_code ignored;
    fs::remove(it->path(), ignored);
  }
}

}  // namespace

std::string prepare_output(const std::string& path) {
  namespace fs = std::filesystem;
  check_writable(path);
  const fs::path target(path);
  if (target.has_parent_path()) {
    std::error_code ec;
    fs::create_directories(target.parent_path(), ec);
    if (ec) throw OutputError(path + ": cannot create its folder (" + ec.message() + ")");
  }
  remove_stale_temporaries(target);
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

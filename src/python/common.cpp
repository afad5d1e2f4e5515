#include "python/common.hpp"

#include <pybind11/numpy.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <thread>

#include "io/sweep_csv.hpp"

namespace ofc::python {

namespace {

/// The first value of a dict that JSON cannot hold, as (key path, what it is), in the key path
/// notation of io/json_reader.hpp (`controller.Kp.position`, `initial.q[2]`).
std::optional<std::pair<std::string, std::string>> first_non_json(py::handle v, const std::string& path) {
  if (v.is_none() || py::isinstance<py::bool_>(v) || py::isinstance<py::int_>(v) || py::isinstance<py::str>(v))
    return std::nullopt;
  if (py::isinstance<py::float_>(v)) {
    const double x = v.cast<double>();
    if (std::isfinite(x)) return std::nullopt;
    return std::make_pair(path, "a finite number (JSON has no NaN or infinity), got " + py::repr(v).cast<std::string>());
  }
  if (py::isinstance<py::dict>(v)) {
    for (auto item : v.cast<py::dict>()) {
      if (!py::isinstance<py::str>(item.first))
        return std::make_pair(path, "keys that are str, got the key " + py::repr(item.first).cast<std::string>());
      const std::string key = item.first.cast<std::string>();
      if (auto bad = first_non_json(item.second, path.empty() ? key : path + "." + key)) return bad;
    }
    return std::nullopt;
  }
  if (py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v)) {
    std::size_t i = 0;
    for (auto x : v)
      if (auto bad = first_non_json(x, path + "[" + std::to_string(i++) + "]")) return bad;
    return std::nullopt;
  }
  return std::make_pair(path, "a JSON value (dict, list, str, int, float, bool or None), got " +
                                  py::str(py::type::of(v).attr("__name__")).cast<std::string>());
}

/// A field as an integer (all of it), or nullopt.
std::optional<long long> integer_of(const std::string& f) {
  if (f.empty()) return std::nullopt;
  errno = 0;
  char* end = nullptr;
  const long long v = std::strtoll(f.c_str(), &end, 10);
  if (errno != 0 || end != f.c_str() + f.size()) return std::nullopt;
  return v;
}

/// A field as a double (all of it; empty: NaN), or nullopt. strtod reads the shortest
/// round-trip text of io::format_double back to the same bits.
std::optional<double> number_of(const std::string& f) {
  if (f.empty()) return NAN;
  char* end = nullptr;
  const double v = std::strtod(f.c_str(), &end);
  if (end != f.c_str() + f.size()) return std::nullopt;
  return v;
}

}  // namespace

Document document_of(py::handle arg, const py::object& base_dir) {
  Document d;
  const py::module_ os = py::module_::import("os");
  if (py::isinstance<py::dict>(arg)) {
    std::string dir;
    if (!base_dir.is_none()) {
      const py::object p = os.attr("fspath")(base_dir);
      if (!py::isinstance<py::str>(p)) argument_error("base_dir", "expected a str or os.PathLike folder");
      dir = p.cast<std::string>();
    }
    d.file = dir.empty() ? "<dict>" : (std::filesystem::path(dir) / "<dict>").string();
    if (auto bad = first_non_json(arg, "")) throw InputError(d.file, bad->first, "expected " + bad->second);
    d.text = py::module_::import("json").attr("dumps")(arg).cast<std::string>();
    return d;
  }
  if (py::isinstance<py::str>(arg) || py::hasattr(arg, "__fspath__")) {
    if (!base_dir.is_none()) argument_error("base_dir", "expected None for a file (relative paths resolve against its folder)");
    const py::object p = os.attr("fspath")(arg);
    if (!py::isinstance<py::str>(p)) throw py::type_error("expected a str path, an os.PathLike of str or a dict");
    d.path = p.cast<std::string>();
    d.file = d.path;
    return d;
  }
  throw py::type_error("expected a path (str or os.PathLike) or a dict, got " +
                       py::str(py::type::of(arg).attr("__name__")).cast<std::string>());
}

void argument_error(const std::string& key, const std::string& what) { throw InputError("arguments", key, what); }

void json_value_error(const std::string& file, const char* what) {
  std::string w = what;  // without the JSON library's "[json.exception.type_error.302] " (as the CLI says it)
  if (!w.empty() && w.front() == '[') {
    const std::size_t close = w.find("] ");
    if (close != std::string::npos) w = w.substr(close + 2);
  }
  throw InputError(file, "", "a value of an unexpected type or range (" + w + ")");
}

void warn(const std::vector<std::string>& warnings) {
  for (const auto& w : warnings)
    if (PyErr_WarnEx(PyExc_UserWarning, w.c_str(), 1) != 0) throw py::error_already_set();
}

py::object from_json(const std::string& text) { return py::module_::import("json").attr("loads")(text); }

py::dict columns_of_fields(const std::vector<std::string>& names, const std::vector<std::vector<std::string>>& rows) {
  py::dict out;
  const std::size_t n = rows.size();
  for (std::size_t c = 0; c < names.size(); ++c) {
    auto field = [&](std::size_t r) -> const std::string& {
      static const std::string empty;
      return c < rows[r].size() ? rows[r][c] : empty;
    };
    bool integers = n > 0, numbers = true;
    for (std::size_t r = 0; r < n && (integers || numbers); ++r) {
      if (integers && !integer_of(field(r))) integers = false;
      if (numbers && !number_of(field(r))) numbers = false;
    }
    if (integers) {
      py::array_t<long long> a(static_cast<py::ssize_t>(n));
      auto m = a.mutable_unchecked<1>();
      for (std::size_t r = 0; r < n; ++r) m(static_cast<py::ssize_t>(r)) = *integer_of(field(r));
      out[py::str(names[c])] = a;
    } else if (numbers) {
      py::array_t<double> a(static_cast<py::ssize_t>(n));
      auto m = a.mutable_unchecked<1>();
      for (std::size_t r = 0; r < n; ++r) m(static_cast<py::ssize_t>(r)) = *number_of(field(r));
      out[py::str(names[c])] = a;
    } else {
      py::list l;
      for (std::size_t r = 0; r < n; ++r) l.append(py::str(field(r)));
      out[py::str(names[c])] = py::module_::import("numpy").attr("array")(l, py::arg("dtype") = "object");
    }
  }
  return out;
}

py::dict columns_of_doubles(const std::vector<std::string>& names, const std::vector<std::vector<double>>& rows) {
  py::dict out;
  const auto n = static_cast<py::ssize_t>(rows.size());
  for (std::size_t c = 0; c < names.size(); ++c) {
    py::array_t<double> a(n);
    auto m = a.mutable_unchecked<1>();
    for (py::ssize_t r = 0; r < n; ++r) m(r) = c < rows[r].size() ? rows[r][c] : NAN;
    out[py::str(names[c])] = a;
  }
  return out;
}

py::dict columns_of_csv(const std::string& text) {
  std::istringstream in(text);
  std::string line;
  std::vector<std::string> names;
  std::vector<std::vector<std::string>> rows;
  bool header = true;
  while (std::getline(in, line)) {
    if (line.empty() || line.front() == '#') continue;
    if (header) {
      names = io::split_csv_line(line);
      header = false;
    } else {
      rows.push_back(io::split_csv_line(line));
    }
  }
  return columns_of_fields(names, rows);
}

Progress::Progress(py::object callback, double interval)
    : callback_(std::move(callback)), enabled_(!callback_.is_none()), interval_(interval) {
  if (enabled_ && !PyCallable_Check(callback_.ptr()))
    argument_error("progress", "expected None or a callable progress(done, total)");
}

Progress::~Progress() = default;

void Progress::report(double done, double total, bool force) {
  if (!enabled_ || stop_.load()) return;
  {  // throttled before taking the GIL, so that runs in other threads do not wait for it
    const auto now = std::chrono::steady_clock::now();
    std::lock_guard<std::mutex> lock(mutex_);
    if (!force && now - last_ < interval_) return;
    last_ = now;
  }
  py::gil_scoped_acquire gil;  // serialises the calls, from whichever thread
  if (stop_.load()) return;
  try {
    callback_(done, total);
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();  // Ctrl-C (on the main thread)
  } catch (py::error_already_set& e) {
    error_ = std::make_unique<py::error_already_set>(std::move(e));
    stop_.store(true);
  }
}

void Progress::rethrow() {
  if (!error_) return;
  py::error_already_set e = std::move(*error_);
  error_.reset();
  throw e;
}

int jobs_of(int jobs) {
  if (jobs < 0) argument_error("jobs", "expected 0 (every core) or a positive number of threads, got " + std::to_string(jobs));
  return jobs > 0 ? jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

}  // namespace ofc::python

#pragma once
/// What every binding of the `ofc` module shares (docs/python.md): a command's input as a path or
/// a dict, its arguments checked with InputError("arguments", name, ...), the library's text
/// results as Python objects (JSON through json.loads, CSV as numpy columns), warnings as Python
/// warnings, and the progress callback called from worker threads under the GIL.
#include <pybind11/pybind11.h>

#include <atomic>
#include <chrono>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "io/input_error.hpp"
#include "io/json_reader.hpp"

namespace ofc::python {

namespace py = pybind11;

/// A command's input document: a file (path) or a dict given as JSON text named `file`
/// ("<dict>", or base_dir/"<dict>": relative paths inside it resolve against its folder).
struct Document {
  std::string path;  ///< the file; empty for a dict
  std::string text;  ///< a dict's JSON text
  std::string file;  ///< the name messages give (the path, or "<dict>" in base_dir)
  bool from_dict() const { return path.empty(); }
};

/// `arg` a str / os.PathLike (base_dir must then be None) or a dict of JSON values (every key a
/// str, every float finite: else InputError naming the key path). Needs the GIL.
Document document_of(py::handle arg, const py::object& base_dir);

/// InputError("arguments", key, what): an argument of a module function out of its range.
[[noreturn]] void argument_error(const std::string& key, const std::string& what);

/// Python warnings (UserWarning) for the library's warnings. Needs the GIL.
void warn(const std::vector<std::string>& warnings);

/// json.loads(text). Needs the GIL.
py::object from_json(const std::string& text);

/// Table text (a header row, then rows; lines starting with '#' skipped) as {name: numpy array}:
/// int64 where every field is an integer, float64 where every field is a number or empty (NaN),
/// else an array of str. Needs the GIL.
py::dict columns_of_csv(const std::string& text);
/// {name: float64 array} of rows of numbers (row r, column c: rows[r][c]). Needs the GIL.
py::dict columns_of_doubles(const std::vector<std::string>& names, const std::vector<std::vector<double>>& rows);
/// The same as columns_of_csv from fields already split.
py::dict columns_of_fields(const std::vector<std::string>& names, const std::vector<std::vector<std::string>>& rows);

/// Runs `f` (without the GIL when `release`); a JSON exception that escaped io/'s checks becomes
/// the InputError the CLI reports for it, naming `file`.
[[noreturn]] void json_value_error(const std::string& file, const char* what);
template <class F>
auto without_gil(const std::string& file, F&& f) -> decltype(f()) {
  try {
    py::gil_scoped_release release;
    return f();
  } catch (const io::JsonError& e) {
    json_value_error(file, e.what());
  }
}

/// The optional `progress(done, total)` callback: report() may be called from any thread
/// without the GIL; it takes the GIL, calls the callback at most every `interval` (and always
/// when `force`), and checks for Ctrl-C. An exception the callback raises (or KeyboardInterrupt)
/// sets stop() and is raised by rethrow() once the run is over.
class Progress {
 public:
  explicit Progress(py::object callback, double interval = 0.1);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;
  bool enabled() const { return enabled_; }
  void report(double done, double total, bool force = false);
  const std::atomic<bool>& stop() const { return stop_; }
  /// Raises the callback's exception, if any. Needs the GIL.
  void rethrow();

 private:
  py::object callback_;
  bool enabled_;
  std::chrono::duration<double> interval_;
  std::chrono::steady_clock::time_point last_{};
  std::mutex mutex_;  ///< guards last_
  std::atomic<bool> stop_{false};
  std::unique_ptr<py::error_already_set> error_;
};

/// Threads: 0 means every core.
int jobs_of(int jobs);

}  // namespace ofc::python

// The Python module `ofc` (docs/python.md): the commands of the CLI as functions over the same
// library, their results as dicts and numpy arrays, invalid input as ofc.InputError.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "cli/version.hpp"
#include "io/input_error.hpp"
#include "io/output_file.hpp"
#include "python/bindings.hpp"

namespace py = pybind11;

PYBIND11_MODULE(ofc, m) {
  m.doc() = "ofc: output-feedback tracking control of mechanical systems on R^n x SO(3)^l (docs/python.md)";
  m.attr("__version__") = ofc::version_string();  // what `ofc --version` prints after "ofc "
  // ofc.InputError(ValueError): the message names the file and the key path, also its attributes.
  static py::exception<ofc::InputError> input_error(m, "InputError", PyExc_ValueError);
  input_error.attr("file") = py::none();
  input_error.attr("key_path") = py::none();
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const ofc::InputError& e) {
      const auto type = py::reinterpret_borrow<py::object>(input_error.ptr());
      py::object error = type(e.what());
      error.attr("file") = e.file();
      error.attr("key_path") = e.key_path();
      PyErr_SetObject(input_error.ptr(), error.ptr());
    } catch (const ofc::io::OutputError& e) {
      PyErr_SetString(PyExc_OSError, e.what());
    }
  });
  ofc::python::bind_runs(m);
  ofc::python::bind_campaigns(m);
  ofc::python::bind_analyses(m);
}

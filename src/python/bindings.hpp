#pragma once
/// The module's functions, bound in groups (src/python/module.cpp calls them once).
#include <pybind11/pybind11.h>

namespace ofc::python {

void bind_runs(pybind11::module_& m);       ///< simulate, check, export (runs.cpp)
void bind_campaigns(pybind11::module_& m);  ///< sweep, region, margins, tune (campaigns.cpp)
void bind_analyses(pybind11::module_& m);   ///< certify, loop, design (analyses.cpp)

}  // namespace ofc::python

#pragma once
/// The three integrators ofc offers (simulation/ode_integrator.hpp), each with a printable name,
/// for the tests that run one assertion on every one of them.
#include "simulation/ode_integrator.hpp"

namespace ofc::test {

struct MethodCase {
  simulation::Method method;
  const char* name;
};

inline constexpr MethodCase kMethodCases[] = {{simulation::Method::cvode_adams, "cvode_adams"},
                                              {simulation::Method::cvode_bdf, "cvode_bdf"},
                                              {simulation::Method::arkode_erk, "arkode_erk"}};

}  // namespace ofc::test

#pragma once
/// A controller exported by `ofc export`, compiled into a shared object and loaded with dlopen,
/// run by the closed loop in place of ofc's own (`ofc simulate --controller-lib`): the plant,
/// sensor and integrator stay ofc's, the command comes from the C code (docs/reference/export.md).
///
/// The C state lives in this object (its size from <prefix>sizes); the loop's controller state
/// xc is empty. Sampled data only. A non-zero return of <prefix>step makes the command NaN, so
/// that the run ends `diverged (non-finite command)` instead of flying on a zeroed command.
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "controllers/controller.hpp"
#include "systems/mechanical_system.hpp"

namespace ofc::exporter {

/// The library cannot be loaded, lacks a function, or does not fit the scenario's system.
class LoadError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class LoadedController final : public controllers::Controller {
 public:
  /// Loads `path` (dlopen) and resolves <prefix>init, <prefix>step and <prefix>sizes; checks that
  /// its measurement and command sizes are `ny` and `nu`. Throws LoadError naming the file.
  /// `plant`: when its actuator command is not u itself (logs_actuator_command: the arm in
  /// operational space, tau = J^T u (41)), the exported step returns that command c while the loop
  /// expects u and applies c = A(y) u itself; then u = plant.input_from_command(y, c) (for the arm
  /// u = J^-T tau, J the plant's at y). nullptr: the command is u.
  LoadedController(const std::string& path, const std::string& prefix, int ny, int nu,
                   const systems::MechanicalSystem* plant = nullptr);
  ~LoadedController() override;
  LoadedController(const LoadedController&) = delete;
  LoadedController& operator=(const LoadedController&) = delete;

  bool single_precision() const { return real_bytes_ == sizeof(float); }

  int state_size() const override { return 0; }
  void init(double t0, const double* y0, double* xc) override;
  void sample(double t, double T, const double* y, const Vec& v_true, const double* xc, Vec& u, double* xc_next) override;
  /// Continuous time has no exported controller: throws std::logic_error.
  void derivative(double t, const double* y, const Vec& v_true, const double* xc, Vec& u, double* xc_dot) override;

 private:
  using InitFn = void (*)(void*, const void*);
  using StepFn = int (*)(void*, double, const void*, void*);
  void* handle_ = nullptr;
  InitFn init_ = nullptr;
  StepFn step_ = nullptr;
  int ny_, nu_;
  const systems::MechanicalSystem* plant_ = nullptr;  ///< set when the command must be mapped back to u
  unsigned long real_bytes_ = 0;
  std::vector<double> state_;  // the C state (double-aligned storage)
  std::vector<double> y_d_, u_d_;
  std::vector<float> y_f_, u_f_;
};

}  // namespace ofc::exporter

#include "export/loaded_controller.hpp"

#include <dlfcn.h>

#include <limits>

namespace ofc::exporter {

namespace {

void* symbol(void* handle, const std::string& path, const std::string& name) {
  dlerror();
  void* s = dlsym(handle, name.c_str());
  if (!s) throw LoadError(path + ": no function `" + name + "` (exported with another --prefix?)");
  return s;
}

}  // namespace

LoadedController::LoadedController(const std::string& path, const std::string& prefix, int ny, int nu,
                                   const systems::MechanicalSystem* plant)
    : ny_(ny), nu_(nu), plant_(plant && plant->logs_actuator_command() ? plant : nullptr) {
  // A path without a slash would be searched for on the library path: make it relative to here.
  const std::string where = path.find('/') == std::string::npos ? "./" + path : path;
  handle_ = dlopen(where.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle_) {
    const char* why = dlerror();
    throw LoadError(path + ": cannot load the controller library (" + (why ? why : "dlopen failed") + ")");
  }
  try {
    // POSIX guarantees that a dlsym result converts to a function pointer.
    init_ = reinterpret_cast<InitFn>(symbol(handle_, path, prefix + "init"));
    step_ = reinterpret_cast<StepFn>(symbol(handle_, path, prefix + "step"));
    auto sizes = reinterpret_cast<void (*)(unsigned long*)>(symbol(handle_, path, prefix + "sizes"));
    unsigned long s[4] = {0, 0, 0, 0};
    sizes(s);
    if (s[0] != static_cast<unsigned long>(ny) || s[1] != static_cast<unsigned long>(nu))
      throw LoadError(path + ": the controller takes " + std::to_string(s[0]) + " measurements and gives " +
                      std::to_string(s[1]) + " commands; the scenario's system has " + std::to_string(ny) + " and " +
                      std::to_string(nu));
    if (s[3] != sizeof(double) && s[3] != sizeof(float))
      throw LoadError(path + ": its real type has " + std::to_string(s[3]) + " bytes, expected a double or a float");
    real_bytes_ = s[3];
    state_.assign(s[2] / sizeof(double) + 1, 0.0);
  } catch (...) {
    dlclose(handle_);
    throw;
  }
  y_d_.resize(static_cast<std::size_t>(ny));
  u_d_.resize(static_cast<std::size_t>(nu));
  y_f_.resize(static_cast<std::size_t>(ny));
  u_f_.resize(static_cast<std::size_t>(nu));
}

LoadedController::~LoadedController() {
  if (handle_) dlclose(handle_);
}

void LoadedController::init(double /*t0*/, const double* y0, double* /*xc*/) {
  if (single_precision()) {
    for (int j = 0; j < ny_; ++j) y_f_[j] = static_cast<float>(y0[j]);
    init_(state_.data(), y_f_.data());
  } else {
    init_(state_.data(), y0);
  }
}

void LoadedController::sample(double t, double /*T*/, const double* y, const Vec& /*v_true*/, const double* /*xc*/, Vec& u,
                              double* /*xc_next*/) {
  u.resize(nu_);
  int rc = 0;
  if (single_precision()) {
    for (int j = 0; j < ny_; ++j) y_f_[j] = static_cast<float>(y[j]);
    rc = step_(state_.data(), t, y_f_.data(), u_f_.data());
    for (int j = 0; j < nu_; ++j) u(j) = u_f_[j];
  } else {
    rc = step_(state_.data(), t, y, u_d_.data());
    for (int j = 0; j < nu_; ++j) u(j) = u_d_[j];
  }
  if (rc != 0) {
    u.setConstant(std::numeric_limits<double>::quiet_NaN());
  } else if (plant_) {  // c -> u, which the loop maps back by c = A u (tau = J^T u (41))
    const Vec c = u;
    plant_->input_from_command(y, c.data(), u);
  }
}

void LoadedController::derivative(double, const double*, const Vec&, const double*, Vec&, double*) {
  throw std::logic_error("an exported controller runs in sampled data only (sampling.period > 0)");
}

}  // namespace ofc::exporter

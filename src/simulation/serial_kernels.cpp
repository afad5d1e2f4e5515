#include "simulation/serial_kernels.hpp"

#include <cmath>

namespace ofc::simulation::detail {

namespace {

inline sunindextype length(N_Vector v) { return NV_LENGTH_S(v); }
inline double* data(N_Vector v) { return NV_DATA_S(v); }

}  // namespace

// z = a x + b y, by SUNDIALS' cases in SUNDIALS' order (N_VLinearSum_Serial of 6.4): each case
// is written as the library computes it, which matters where the rounding differs (a == b:
// a (x + y), not a x + a y) and for the sign of a zero result (a == b == -1: -y - x). The
// library sends z == y with b == 1, and z == x with a == 1, to an in-place axpy first; entry by
// entry that computes what the cases below compute for the same a and b, so they need no branch.
void linear_sum(sunrealtype a, N_Vector x, sunrealtype b, N_Vector y, N_Vector z) {
  const sunindextype n = length(x);
  const double* xd = data(x);
  const double* yd = data(y);
  double* zd = data(z);
  if (a == 1.0 && b == 1.0) {
    for (sunindextype i = 0; i < n; ++i) zd[i] = xd[i] + yd[i];
    return;
  }
  if (a == 1.0 && b == -1.0) {
    for (sunindextype i = 0; i < n; ++i) zd[i] = xd[i] - yd[i];
    return;
  }
  if (a == -1.0 && b == 1.0) {
    for (sunindextype i = 0; i < n; ++i) zd[i] = yd[i] - xd[i];
    return;
  }
  if (a == 1.0) {  // b y + x
    for (sunindextype i = 0; i < n; ++i) zd[i] = b * yd[i] + xd[i];
    return;
  }
  if (b == 1.0) {  // a x + y
    for (sunindextype i = 0; i < n; ++i) zd[i] = a * xd[i] + yd[i];
    return;
  }
  if (a == -1.0) {  // b y - x
    for (sunindextype i = 0; i < n; ++i) zd[i] = b * yd[i] - xd[i];
    return;
  }
  if (b == -1.0) {  // a x - y
    for (sunindextype i = 0; i < n; ++i) zd[i] = a * xd[i] - yd[i];
    return;
  }
  if (a == b) {
    for (sunindextype i = 0; i < n; ++i) zd[i] = a * (xd[i] + yd[i]);
    return;
  }
  if (a == -b) {
    for (sunindextype i = 0; i < n; ++i) zd[i] = a * (xd[i] - yd[i]);
    return;
  }
  for (sunindextype i = 0; i < n; ++i) zd[i] = a * xd[i] + b * yd[i];
}

void scale(sunrealtype c, N_Vector x, N_Vector z) {
  const sunindextype n = length(x);
  const double* xd = data(x);
  double* zd = data(z);
  if (z == x) {
    for (sunindextype i = 0; i < n; ++i) zd[i] = c * zd[i];
  } else if (c == 1.0) {
    for (sunindextype i = 0; i < n; ++i) zd[i] = xd[i];
  } else if (c == -1.0) {
    for (sunindextype i = 0; i < n; ++i) zd[i] = -xd[i];
  } else {
    for (sunindextype i = 0; i < n; ++i) zd[i] = c * xd[i];
  }
}

void abs_value(N_Vector x, N_Vector z) {
  const sunindextype n = length(x);
  const double* xd = data(x);
  double* zd = data(z);
  for (sunindextype i = 0; i < n; ++i) zd[i] = std::fabs(xd[i]);
}

void inverse(N_Vector x, N_Vector z) {
  const sunindextype n = length(x);
  const double* xd = data(x);
  double* zd = data(z);
  for (sunindextype i = 0; i < n; ++i) zd[i] = 1.0 / xd[i];
}

void add_const(N_Vector x, sunrealtype b, N_Vector z) {
  const sunindextype n = length(x);
  const double* xd = data(x);
  double* zd = data(z);
  for (sunindextype i = 0; i < n; ++i) zd[i] = xd[i] + b;
}

void constant(sunrealtype c, N_Vector z) {
  const sunindextype n = length(z);
  double* zd = data(z);
  for (sunindextype i = 0; i < n; ++i) zd[i] = c;
}

void product(N_Vector x, N_Vector y, N_Vector z) {
  const sunindextype n = length(x);
  const double* xd = data(x);
  const double* yd = data(y);
  double* zd = data(z);
  for (sunindextype i = 0; i < n; ++i) zd[i] = xd[i] * yd[i];
}

// sum_i (x_i w_i)^2 from i = 0 up, the square of the product as SUNDIALS squares it.
sunrealtype wsqr_sum_local(N_Vector x, N_Vector w) {
  const sunindextype n = length(x);
  const double* xd = data(x);
  const double* wd = data(w);
  double sum = 0.0;
  for (sunindextype i = 0; i < n; ++i) {
    const double p = xd[i] * wd[i];
    sum += p * p;
  }
  return sum;
}

sunrealtype wrms_norm(N_Vector x, N_Vector w) { return std::sqrt(wsqr_sum_local(x, w) / static_cast<double>(length(x))); }

// Z_i = a_i x + Y_i; nvec == 1 is SUNDIALS' N_VLinearSum(a_0, x, 1, Y_0, Z_0), whose every case
// with b = 1 computes the same bits as a_0 x + Y_0.
int scale_add_multi(int nvec, sunrealtype* a, N_Vector x, N_Vector* Y, N_Vector* Z) {
  if (nvec == 1) {
    linear_sum(a[0], x, 1.0, Y[0], Z[0]);
    return 0;
  }
  const sunindextype n = length(x);
  const double* xd = data(x);
  for (int k = 0; k < nvec; ++k) {
    const double* yd = data(Y[k]);
    double* zd = data(Z[k]);
    const double ak = a[k];
    for (sunindextype i = 0; i < n; ++i) zd[i] = ak * xd[i] + yd[i];
  }
  return 0;
}

int scale_vector_array(int nvec, sunrealtype* c, N_Vector* X, N_Vector* Z) {
  if (nvec == 1) {
    scale(c[0], X[0], Z[0]);
    return 0;
  }
  const sunindextype n = length(Z[0]);
  for (int k = 0; k < nvec; ++k) {
    const double* xd = data(X[k]);
    double* zd = data(Z[k]);
    const double ck = c[k];
    for (sunindextype i = 0; i < n; ++i) zd[i] = ck * xd[i];
  }
  return 0;
}

// ERKStep forms every stage and both solutions with this one; SUNDIALS' loops over the vectors,
// then over the entries, reloading c[i] and re-storing z on each pass. This keeps each entry in
// a register across the vectors, with SUNDIALS' operations in SUNDIALS' order per entry
// (z_j = c_0 x_0j, then z_j += c_i x_ij for i = 1, 2, ...; z_j *= c_0 first when X[0] is z; no
// multiply when also c_0 = 1). A z that is also one of X[1..] (where the order of the passes
// matters) goes to SUNDIALS' own function.
int small_linear_combination(int nvec, sunrealtype* c, N_Vector* X, N_Vector z) {
  constexpr int kMax = 16;
  if (nvec == 1) {
    scale(c[0], X[0], z);
    return 0;
  }
  if (nvec == 2) {
    linear_sum(c[0], X[0], c[1], X[1], z);
    return 0;
  }
  if (nvec > kMax) return N_VLinearCombination_Serial(nvec, c, X, z);
  const double* x[kMax];
  for (int i = 1; i < nvec; ++i) {
    if (X[i] == z) return N_VLinearCombination_Serial(nvec, c, X, z);
    x[i] = data(X[i]);
  }
  const sunindextype n = length(z);
  double* zd = data(z);
  const double* x0 = data(X[0]);
  const double c0 = c[0];
  const int mode = X[0] != z ? 0 : c0 == 1.0 ? 1 : 2;  // as N_VLinearCombination_Serial's three cases
  for (sunindextype j = 0; j < n; ++j) {
    double acc = mode == 0 ? c0 * x0[j] : mode == 1 ? zd[j] : zd[j] * c0;
    for (int i = 1; i < nvec; ++i) acc += c[i] * x[i][j];
    zd[j] = acc;
  }
  return 0;
}

void install_serial_kernels(N_Vector v) {
  N_Vector_Ops ops = v->ops;
  ops->nvlinearsum = &linear_sum;
  ops->nvscale = &scale;
  ops->nvabs = &abs_value;
  ops->nvinv = &inverse;
  ops->nvaddconst = &add_const;
  ops->nvconst = &constant;
  ops->nvprod = &product;
  ops->nvwrmsnorm = &wrms_norm;
  ops->nvwsqrsumlocal = &wsqr_sum_local;
  ops->nvscaleaddmulti = &scale_add_multi;
  ops->nvscalevectorarray = &scale_vector_array;
  ops->nvlinearcombination = &small_linear_combination;
}

}  // namespace ofc::simulation::detail

#pragma once
/// The serial N_Vector operations SUNDIALS' integrators spend their time in, compiled with
/// ofc, for the small state vectors of a closed loop.
///
/// Why by hand: Debian 12's SUNDIALS 6.4.1 libraries are built without optimisation (their
/// N_VWSqrSumLocal_Serial keeps every local on the stack; `gdb -batch -ex "disassemble
/// N_VWSqrSumLocal_Serial" /usr/lib/x86_64-linux-gnu/libsundials_cvode.so.6.4.1`), and on a
/// 7-vector the vector operations were a third of a CVODE run's instructions
/// (docs/studies/performance_limits.md). The ones here compute, entry by entry, the same
/// operations in the same order as SUNDIALS' serial ones, including the special cases of
/// N_VLinearSum that change the rounding (a == b gives a (x + y)), so the results are bit for
/// bit SUNDIALS' (tests/simulation/serial_kernels_test.cpp compares each with the library's on
/// random data and every aliasing; no -ffast-math or FMA contraction in this build). The
/// reductions keep SUNDIALS' sequential order: the compiler may not reorder floating-point sums.
#include <nvector/nvector_serial.h>

namespace ofc::simulation::detail {

/// Replaces the operations below in the ops table of `v` (its clones inherit them). `v` must be
/// a serial vector with fused operations enabled (N_VEnableFusedOps_Serial).
void install_serial_kernels(N_Vector v);

// The kernels, for the test that compares them with SUNDIALS' own.
void linear_sum(sunrealtype a, N_Vector x, sunrealtype b, N_Vector y, N_Vector z);
void scale(sunrealtype c, N_Vector x, N_Vector z);
void abs_value(N_Vector x, N_Vector z);
void inverse(N_Vector x, N_Vector z);
void add_const(N_Vector x, sunrealtype b, N_Vector z);
void constant(sunrealtype c, N_Vector z);
void product(N_Vector x, N_Vector y, N_Vector z);
sunrealtype wrms_norm(N_Vector x, N_Vector w);
sunrealtype wsqr_sum_local(N_Vector x, N_Vector w);
int scale_add_multi(int nvec, sunrealtype* a, N_Vector x, N_Vector* Y, N_Vector* Z);
int scale_vector_array(int nvec, sunrealtype* c, N_Vector* X, N_Vector* Z);
int small_linear_combination(int nvec, sunrealtype* c, N_Vector* X, N_Vector z);

}  // namespace ofc::simulation::detail

// The integrators' vector operations (src/simulation/serial_kernels.cpp) replace SUNDIALS' serial
// ones for speed and must give the same bits: CVODE and ERKStep form every step with them, so
// one rounding apart would change every run's numbers. Each is compared here with the function
// of the installed SUNDIALS (the oracle) on random data of mixed magnitudes, with the special
// coefficients (1, -1, 0, a == b, a == -b) and every aliasing of output and inputs the library
// treats as its own case.
#include <gtest/gtest.h>

#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>

#include <cmath>
#include <cstring>
#include <functional>
#include <random>
#include <vector>

#include "simulation/serial_kernels.hpp"

namespace {

namespace kern = ofc::simulation::detail;

/// Two identical sets of `count` serial vectors of length n: one for ours, one for SUNDIALS'.
struct Twin {
  SUNContext ctx = nullptr;
  std::vector<N_Vector> ours, theirs;
  Twin(int count, int n) {
    SUNContext_Create(nullptr, &ctx);
    for (int i = 0; i < count; ++i) {
      ours.push_back(N_VNew_Serial(n, ctx));
      theirs.push_back(N_VNew_Serial(n, ctx));
    }
  }
  ~Twin() {
    for (N_Vector x : ours) N_VDestroy(x);
    for (N_Vector x : theirs) N_VDestroy(x);
    SUNContext_Free(&ctx);
  }
  Twin(const Twin&) = delete;
  Twin& operator=(const Twin&) = delete;
  bool same() const {
    for (std::size_t i = 0; i < ours.size(); ++i)
      if (std::memcmp(NV_DATA_S(ours[i]), NV_DATA_S(theirs[i]),
                      sizeof(double) * static_cast<std::size_t>(NV_LENGTH_S(ours[i]))) != 0)
        return false;
    return true;
  }
};

struct Draw {
  std::mt19937_64 rng{11};
  // Mixed magnitudes and signs make the rounding depend on the order and grouping of operations;
  // some exact zeros of either sign test the sign of zero results.
  double operator()() {
    const double u = std::uniform_real_distribution<double>(0.0, 1.0)(rng);
    if (u < 0.04) return 0.0;
    if (u < 0.08) return -0.0;
    return std::uniform_real_distribution<double>(-1.0, 1.0)(rng) *
           std::pow(10.0, std::uniform_real_distribution<double>(-9.0, 9.0)(rng));
  }
  void fill(Twin& t) {
    for (std::size_t i = 0; i < t.ours.size(); ++i)
      for (sunindextype j = 0; j < NV_LENGTH_S(t.ours[i]); ++j) NV_Ith_S(t.ours[i], j) = NV_Ith_S(t.theirs[i], j) = (*this)();
  }
  /// A coefficient that is one of SUNDIALS' special cases about half the time.
  double coefficient(double other) {
    switch (std::uniform_int_distribution<int>(0, 7)(rng)) {
      case 0:
        return 1.0;
      case 1:
        return -1.0;
      case 2:
        return other;
      case 3:
        return -other;
      case 4:
        return 0.0;
      default:
        return (*this)();
    }
  }
};

constexpr int kTrials = 400;
const int kLengths[] = {1, 7, 13};

TEST(SerialKernels, LinearSumIsBitForBitSundialsInEveryCaseAndAliasing) {
  Draw draw;
  long compared = 0;
  for (const int n : kLengths)
    for (int alias = 0; alias < 3; ++alias)  // z apart, z = x, z = y
      for (int trial = 0; trial < kTrials; ++trial) {
        Twin t(3, n);
        draw.fill(t);
        const double a = draw.coefficient(draw()), b = draw.coefficient(a);
        const int zi = alias == 0 ? 2 : alias - 1;
        kern::linear_sum(a, t.ours[0], b, t.ours[1], t.ours[zi]);
        N_VLinearSum_Serial(a, t.theirs[0], b, t.theirs[1], t.theirs[zi]);
        ASSERT_TRUE(t.same()) << "n " << n << " a " << a << " b " << b << " alias " << alias;
        ++compared;
      }
  EXPECT_EQ(compared, 3 * 3 * kTrials);
}

TEST(SerialKernels, ElementwiseOperationsAreBitForBitSundials) {
  Draw draw;
  using Unary = std::function<void(N_Vector, N_Vector)>;
  const std::vector<std::pair<Unary, Unary>> unary{
      {kern::abs_value, N_VAbs_Serial},
      {kern::inverse, N_VInv_Serial},
  };
  for (const int n : kLengths)
    for (int trial = 0; trial < kTrials; ++trial) {
      for (const auto& [ours, theirs] : unary)
        for (const bool in_place : {false, true}) {
          Twin t(2, n);
          draw.fill(t);
          ours(t.ours[0], t.ours[in_place ? 0 : 1]);
          theirs(t.theirs[0], t.theirs[in_place ? 0 : 1]);
          ASSERT_TRUE(t.same());
        }
      for (const bool in_place : {false, true}) {
        Twin t(3, n);
        draw.fill(t);
        const double c = draw.coefficient(draw());
        kern::scale(c, t.ours[0], t.ours[in_place ? 0 : 1]);
        N_VScale_Serial(c, t.theirs[0], t.theirs[in_place ? 0 : 1]);
        ASSERT_TRUE(t.same()) << "scale by " << c;
        kern::add_const(t.ours[1], c, t.ours[in_place ? 1 : 2]);
        N_VAddConst_Serial(t.theirs[1], c, t.theirs[in_place ? 1 : 2]);
        ASSERT_TRUE(t.same()) << "add " << c;
        kern::product(t.ours[0], t.ours[1], t.ours[in_place ? 0 : 2]);
        N_VProd_Serial(t.theirs[0], t.theirs[1], t.theirs[in_place ? 0 : 2]);
        ASSERT_TRUE(t.same()) << "product";
        kern::constant(c, t.ours[2]);
        N_VConst_Serial(c, t.theirs[2]);
        ASSERT_TRUE(t.same()) << "constant " << c;
      }
    }
}

TEST(SerialKernels, WeightedNormsAreBitForBitSundials) {
  Draw draw;
  for (const int n : kLengths)
    for (int trial = 0; trial < kTrials; ++trial) {
      Twin t(2, n);
      draw.fill(t);
      const double ours = kern::wrms_norm(t.ours[0], t.ours[1]), theirs = N_VWrmsNorm_Serial(t.theirs[0], t.theirs[1]);
      ASSERT_EQ(std::memcmp(&ours, &theirs, sizeof ours), 0) << ours << " vs " << theirs;
      const double s1 = kern::wsqr_sum_local(t.ours[0], t.ours[1]), s2 = N_VWSqrSumLocal_Serial(t.theirs[0], t.theirs[1]);
      ASSERT_EQ(std::memcmp(&s1, &s2, sizeof s1), 0);
    }
}

TEST(SerialKernels, FusedAndArrayOperationsAreBitForBitSundials) {
  Draw draw;
  long compared = 0;
  for (const int n : kLengths)
    for (int nvec = 1; nvec <= 9; ++nvec)
      for (int trial = 0; trial < kTrials / 10; ++trial) {
        // scale_add_multi: Z_i = a_i x + Y_i, Z apart or Z = Y (the same array).
        for (const bool same_array : {false, true}) {
          Twin t(1 + 2 * nvec, n);
          draw.fill(t);
          std::vector<double> a(static_cast<std::size_t>(nvec));
          for (double& ai : a) ai = draw.coefficient(draw());
          std::vector<N_Vector> Yo(t.ours.begin() + 1, t.ours.begin() + 1 + nvec), Zo(t.ours.begin() + 1 + nvec, t.ours.end());
          std::vector<N_Vector> Yt(t.theirs.begin() + 1, t.theirs.begin() + 1 + nvec),
              Zt(t.theirs.begin() + 1 + nvec, t.theirs.end());
          std::vector<double> a2 = a;
          ASSERT_EQ(kern::scale_add_multi(nvec, a.data(), t.ours[0], Yo.data(), same_array ? Yo.data() : Zo.data()),
                    N_VScaleAddMulti_Serial(nvec, a2.data(), t.theirs[0], Yt.data(), same_array ? Yt.data() : Zt.data()));
          ASSERT_TRUE(t.same()) << "scale_add_multi nvec " << nvec;
        }
        // scale_vector_array: Z_i = c_i X_i, Z apart or Z = X.
        for (const bool same_array : {false, true}) {
          Twin t(2 * nvec, n);
          draw.fill(t);
          std::vector<double> c(static_cast<std::size_t>(nvec));
          for (double& ci : c) ci = draw.coefficient(draw());
          std::vector<N_Vector> Xo(t.ours.begin(), t.ours.begin() + nvec), Zo(t.ours.begin() + nvec, t.ours.end());
          std::vector<N_Vector> Xt(t.theirs.begin(), t.theirs.begin() + nvec), Zt(t.theirs.begin() + nvec, t.theirs.end());
          std::vector<double> c2 = c;
          ASSERT_EQ(kern::scale_vector_array(nvec, c.data(), Xo.data(), same_array ? Xo.data() : Zo.data()),
                    N_VScaleVectorArray_Serial(nvec, c2.data(), Xt.data(), same_array ? Xt.data() : Zt.data()));
          ASSERT_TRUE(t.same()) << "scale_vector_array nvec " << nvec;
        }
        // linear combination: z apart, z = X[0] (c_0 = 1 or not), z = X[last].
        for (int mode = 0; mode < 4; ++mode) {
          Twin t(nvec + 1, n);
          draw.fill(t);
          std::vector<double> c(static_cast<std::size_t>(nvec));
          for (double& ci : c) ci = draw.coefficient(draw());
          if (mode == 2) c[0] = 1.0;
          std::vector<N_Vector> Xo(t.ours.begin(), t.ours.begin() + nvec), Xt(t.theirs.begin(), t.theirs.begin() + nvec);
          N_Vector zo = t.ours[nvec], zt = t.theirs[nvec];
          if (mode == 1 || mode == 2) zo = Xo[0], zt = Xt[0];
          if (mode == 3) zo = Xo[nvec - 1], zt = Xt[nvec - 1];
          std::vector<double> c2 = c;
          ASSERT_EQ(kern::small_linear_combination(nvec, c.data(), Xo.data(), zo),
                    N_VLinearCombination_Serial(nvec, c2.data(), Xt.data(), zt));
          ASSERT_TRUE(t.same()) << "linear combination n " << n << " nvec " << nvec << " mode " << mode;
          ++compared;
        }
      }
  EXPECT_EQ(compared, 3 * 9 * (kTrials / 10) * 4);
}

TEST(SerialKernels, InstalledInTheOpsTableAndInheritedByClones) {
  SUNContext ctx = nullptr;
  SUNContext_Create(nullptr, &ctx);
  N_Vector v = N_VNew_Serial(4, ctx);
  N_VEnableFusedOps_Serial(v, SUNTRUE);
  kern::install_serial_kernels(v);
  N_Vector w = N_VClone(v);
  EXPECT_EQ(w->ops->nvlinearsum, &kern::linear_sum);
  EXPECT_EQ(w->ops->nvwrmsnorm, &kern::wrms_norm);
  EXPECT_EQ(w->ops->nvlinearcombination, &kern::small_linear_combination);
  EXPECT_EQ(w->ops->nvscaleaddmulti, &kern::scale_add_multi);
  N_VDestroy(w);
  N_VDestroy(v);
  SUNContext_Free(&ctx);
}

}  // namespace

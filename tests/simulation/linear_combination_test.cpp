// The integrators' linear combination (src/simulation/ode_integrator.cpp) replaces SUNDIALS'
// N_VLinearCombination_Serial for speed and must give the same bits: ERKStep forms every stage
// with it, so one rounding apart would change every run's numbers. Compared here with SUNDIALS'
// own function on random data in each of its three cases and on the aliasing it hands back.
#include <gtest/gtest.h>

#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>

#include <cmath>
#include <cstring>
#include <random>
#include <vector>

namespace ofc::simulation::detail {
int small_linear_combination(int nvec, sunrealtype* c, N_Vector* X, N_Vector z);
}

namespace {

struct Vectors {
  SUNContext ctx = nullptr;
  std::vector<N_Vector> v;
  Vectors(int count, int n) {
    SUNContext_Create(nullptr, &ctx);
    for (int i = 0; i < count; ++i) v.push_back(N_VNew_Serial(n, ctx));
  }
  ~Vectors() {
    for (N_Vector x : v) N_VDestroy(x);
    SUNContext_Free(&ctx);
  }
};

bool same_bits(N_Vector a, N_Vector b) {
  return std::memcmp(NV_DATA_S(a), NV_DATA_S(b), sizeof(double) * static_cast<std::size_t>(NV_LENGTH_S(a))) == 0;
}

TEST(LinearCombination, BitForBitSundialsSerialInEachCase) {
  std::mt19937_64 rng(7);
  // Mixed magnitudes make the rounding depend on the order of the sums.
  std::uniform_real_distribution<double> mant(-1.0, 1.0), expo(-12.0, 12.0);
  auto draw = [&] { return mant(rng) * std::pow(10.0, expo(rng)); };
  long compared = 0;
  for (const int n : {1, 7, 13}) {
    for (int nvec = 1; nvec <= 9; ++nvec) {
      for (int mode = 0; mode < 4; ++mode) {  // 0: z apart; 1: X[0] = z; 2: X[0] = z, c0 = 1; 3: X[last] = z
        for (int trial = 0; trial < 20; ++trial) {
          Vectors ours(nvec + 1, n), theirs(nvec + 1, n);
          std::vector<double> c(static_cast<std::size_t>(nvec));
          for (double& ci : c) ci = draw();
          if (mode == 2) c[0] = 1.0;
          for (int i = 0; i <= nvec; ++i)
            for (int j = 0; j < n; ++j) NV_Ith_S(ours.v[i], j) = NV_Ith_S(theirs.v[i], j) = draw();
          std::vector<N_Vector> Xo(ours.v.begin(), ours.v.begin() + nvec), Xt(theirs.v.begin(), theirs.v.begin() + nvec);
          N_Vector zo = ours.v[nvec], zt = theirs.v[nvec];
          if (mode == 1 || mode == 2) zo = Xo[0], zt = Xt[0];
          if (mode == 3) zo = Xo[nvec - 1], zt = Xt[nvec - 1];
          std::vector<double> c2 = c;
          const int a = ofc::simulation::detail::small_linear_combination(nvec, c.data(), Xo.data(), zo);
          const int b = N_VLinearCombination_Serial(nvec, c2.data(), Xt.data(), zt);
          ASSERT_EQ(a, b);
          ASSERT_TRUE(same_bits(zo, zt)) << "n " << n << " nvec " << nvec << " mode " << mode;
          ++compared;
        }
      }
    }
  }
  EXPECT_EQ(compared, 3 * 9 * 4 * 20);
}

}  // namespace
